# Build the libFuzzer targets (clang; Debian: clang libclang-rt-14-dev libfuzzer-14-dev).
#   make -f fuzz/Makefile            all C targets into build/fuzz/bin
# fuzz/run.py builds through this file, then runs the targets (C and Python).
ROOT   := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
OUT    ?= $(ROOT)/build/fuzz
PYTHON ?= $(ROOT)/.venv/bin/python
CC     := clang

SAN    := -fsanitize=fuzzer,address,undefined,float-divide-by-zero,float-cast-overflow \
          -fno-sanitize-recover=all -fno-omit-frame-pointer
# no -ffast-math: NaN checks must survive (runtime/CMakeLists.txt)
CFLAGS := -std=c99 -O1 -g -Wall -Wextra -Wno-unused-const-variable $(SAN) \
          -I$(ROOT)/runtime/include -I$(ROOT)/runtime/src -I$(ROOT)/generated -I$(OUT) \
          -I$(ROOT)/fuzz/targets
LDLIBS := -lm

RT_SRC := $(wildcard $(ROOT)/runtime/src/*.c)
RT_HDR := $(wildcard $(ROOT)/runtime/src/*.h) $(ROOT)/runtime/include/ph15/ph15.h
GEN_D  := $(ROOT)/generated/ph15_gen.c
GEN_F  := $(ROOT)/generated/ph15_genf.c
GEN_H  := $(wildcard $(ROOT)/generated/*.h)
FZ_HDR := $(wildcard $(ROOT)/fuzz/targets/*.h) $(OUT)/ph15_ranges.h
BIN    := $(OUT)/bin

TARGETS := gen gen_f step step_f init init_f
.PHONY: all
all: $(addprefix $(BIN)/fuzz_,$(TARGETS))

$(OUT)/ph15_ranges.h: $(ROOT)/fuzz/gen_ranges.py $(ROOT)/params/phantom_premium_1_5a.toml \
                      $(ROOT)/derive/params.py
	@mkdir -p $(OUT)
	cd $(ROOT) && PYTHONPATH=$(ROOT) $(PYTHON) fuzz/gen_ranges.py $@

$(BIN)/fuzz_gen: $(ROOT)/fuzz/targets/fuzz_gen.c $(GEN_D) $(GEN_H) $(FZ_HDR)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) -o $@ $< $(GEN_D) $(LDLIBS)

$(BIN)/fuzz_gen_f: $(ROOT)/fuzz/targets/fuzz_gen.c $(GEN_F) $(GEN_H) $(FZ_HDR)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) -DFUZZ_FLOAT -o $@ $< $(GEN_F) $(LDLIBS)

$(BIN)/fuzz_%_f: $(ROOT)/fuzz/targets/fuzz_%.c $(RT_SRC) $(RT_HDR) $(GEN_F) $(GEN_H) $(FZ_HDR)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) -DPH15_USE_FLOAT -o $@ $< $(RT_SRC) $(GEN_F) $(LDLIBS)

$(BIN)/fuzz_%: $(ROOT)/fuzz/targets/fuzz_%.c $(RT_SRC) $(RT_HDR) $(GEN_D) $(GEN_H) $(FZ_HDR)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) -o $@ $< $(RT_SRC) $(GEN_D) $(LDLIBS)
