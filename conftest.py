"""Root pytest configuration: the proof-report plugin applies to every test directory."""

pytest_plugins = ["verify.proof_report"]
