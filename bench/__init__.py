"""Performance benchmarks of the ph15 toolchain (issue #2 "Performance"); ``make bench``.

Benchmarks are not tests: nothing here asserts a timing. Every figure is printed as a ratio
against a baseline measured in the same run (the machine is shared and noisy), with medians
over several rounds. ``python -m bench --help`` lists the options; the results are written
to build/bench/model.json and build/bench/model.md.
"""
