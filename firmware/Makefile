# firmware/Makefile - Cortex-M builds of the ph15 runtime + generated model.
#
#   make -C firmware            both targets, size/stack report, budgets enforced (= `all`)
#   make -C firmware qemu-test  record inputs on the host, replay them on the float build
#                               under qemu-system-arm (mps2-an386), compare with the host
#   make -C firmware cost       instructions per ph15_step under qemu-system-arm -icount on
#                               both targets (M4F on mps2-an386, M7 on mps2-an500),
#                               calibrated in the same run: build/firmware/cost.{md,json}
#   make -C firmware clean
#
# Targets (issue #6):
#   m4f  Cortex-M4F, float build:  -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard,
#        -DPH15_USE_FLOAT, generated/ph15_genf.c
#   m7   Cortex-M7, double build:  -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard,
#        generated/ph15_gen.c
# Both at -O2, the host's warning sets (-Werror), -ffunction-sections/-fdata-sections so
# the linker keeps only what ph15_step and ph15_init reach, -fstack-usage (.su) and
# -fcallgraph-info=su (.ci) for the stack report. Each target links the bare-metal example
# (examples/baremetal_isr.c: vector table + SysTick ISR at 1 kHz calling ph15_step) as its
# footprint image with -nostartfiles and no libc beyond what the objects reference; the
# link map tells size_report.py which library members were pulled in. Budgets:
# budgets.toml (a violation fails the build with a message naming it).
#
# Toolchain: Debian gcc-arm-none-eabi + libnewlib-arm-none-eabi (+ qemu-system-arm for
# qemu-test). Outputs: ../build/firmware/<target>/.

ROOT      := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
FW        := $(ROOT)/firmware
OUT       ?= $(ROOT)/build/firmware
CROSS     ?= arm-none-eabi-
CC        := $(CROSS)gcc
AR        := $(CROSS)ar
SIZE      := $(CROSS)size
NM        := $(CROSS)nm
OBJDUMP   := $(CROSS)objdump
QEMU      ?= qemu-system-arm
PYTHON    ?= python3
# the host venv (record_inputs.py / compare_qemu.py use numpy and the ph15rt binding)
VENV_PY   ?= $(ROOT)/.venv/bin/python
BUDGETS   ?= $(FW)/budgets.toml
QEMU_TIMEOUT ?= 120
# host libraries (libph15.so / libph15f.so) that record_inputs.py / compare_qemu.py load
HOST_LIB_DIR ?= $(ROOT)/build/runtime
HOSTPY    = cd $(ROOT) && PH15RT_LIB_DIR=$(HOST_LIB_DIR) \
            PYTHONPATH=$(ROOT):$(ROOT)/runtime/python $(VENV_PY)

RUNTIME_SRCS := ph15_config.c ph15_info.c ph15_laws.c ph15_ndob.c ph15_reference.c \
                ph15_safety.c ph15_step.c
INCLUDES  := -I$(ROOT)/runtime/include -I$(ROOT)/runtime/src -I$(ROOT)/generated

ARCH_m4f  := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
ARCH_m7   := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
DEFS_m4f  := -DPH15_USE_FLOAT
DEFS_m7   :=
GEN_m4f   := ph15_genf
GEN_m7    := ph15_gen

# same semantics as the host build (runtime/CMakeLists.txt): -O2, no -ffast-math
OPTLEVEL  ?= -O2
EXTRA_CFLAGS ?=
OPT       := -std=c99 $(OPTLEVEL) -ffunction-sections -fdata-sections -fstack-usage \
             -fcallgraph-info=su -MMD -MP $(EXTRA_CFLAGS)
STRICT    := -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror
GENWARN   := -Wall -Wextra -Wpedantic -Wdouble-promotion -Werror
# the bare-metal example / replay mains: the strict set too
APPWARN   := $(STRICT)

TARGETS   := m4f m7

.PHONY: all build report qemu-test qemu-images record cost cost-images clean
.SECONDARY:

all: report

build: $(foreach t,$(TARGETS),$(OUT)/$(t)/libph15.a $(OUT)/$(t)/baremetal_isr.elf)

report: build
	$(PYTHON) $(FW)/size_report.py --budgets $(BUDGETS) --out $(OUT) \
	  --nm $(NM) --size $(SIZE) --objdump $(OBJDUMP) $(TARGETS)

# --- objects --------------------------------------------------------------------------

define target_rules
$(OUT)/$(1)/rt/%.o: $(ROOT)/runtime/src/%.c | $(OUT)/$(1)/rt
	$(CC) $(ARCH_$(1)) $(DEFS_$(1)) $(OPT) $(STRICT) $(INCLUDES) -c $$< -o $$@

$(OUT)/$(1)/gen/$(GEN_$(1)).o: $(ROOT)/generated/$(GEN_$(1)).c | $(OUT)/$(1)/gen
	$(CC) $(ARCH_$(1)) $(DEFS_$(1)) $(OPT) $(GENWARN) $(INCLUDES) -c $$< -o $$@

$(OUT)/$(1)/libph15.a: $(addprefix $(OUT)/$(1)/rt/,$(RUNTIME_SRCS:.c=.o)) \
                       $(OUT)/$(1)/gen/$(GEN_$(1)).o
	rm -f $$@
	$(AR) rcs $$@ $$^

$(OUT)/$(1)/app/baremetal_isr.o: $(FW)/examples/baremetal_isr.c | $(OUT)/$(1)/app
	$(CC) $(ARCH_$(1)) $(DEFS_$(1)) $(OPT) $(APPWARN) $(INCLUDES) -c $$< -o $$@

# footprint image: vector table and reset handler of the example, no crt0, libc/libm only
# for the symbols the objects reference (the map lists them)
$(OUT)/$(1)/baremetal_isr.elf: $(OUT)/$(1)/app/baremetal_isr.o $(OUT)/$(1)/libph15.a \
                               $(FW)/examples/cortexm.ld
	$(CC) $(ARCH_$(1)) -nostartfiles -Wl,--gc-sections -Wl,-T,$(FW)/examples/cortexm.ld \
	  -Wl,-Map,$(OUT)/$(1)/baremetal_isr.map -Wl,--print-memory-usage \
	  $(OUT)/$(1)/app/baremetal_isr.o $(OUT)/$(1)/libph15.a -lm -lc -lgcc -o $$@

$(OUT)/$(1)/rt $(OUT)/$(1)/gen $(OUT)/$(1)/app:
	mkdir -p $$@
endef
$(foreach t,$(TARGETS),$(eval $(call target_rules,$(t))))
-include $(wildcard $(OUT)/*/*/*.d)

# --- QEMU replay (float build on mps2-an386, Arm semihosting) --------------------------
# The image: qemu/startup_mps2.c (vector table, reset handler, SYS_WRITE0/SYS_EXIT; no
# crt0, no newlib stdio or rdimon needed) + qemu/replay_main.c + the m4f libph15.a, linked
# with examples/cortexm.ld (the MPS2 memory map). The recorded inputs are regenerated at
# build time from the host double runtime (record_inputs.py; deterministic, not committed).

REPLAY    := $(OUT)/qemu
REC_H     := $(REPLAY)/recorded_inputs.h
REC_NPZ   := $(REPLAY)/recorded.npz
QEMU_SRCS := $(FW)/qemu/replay_main.c $(FW)/qemu/startup_mps2.c

record: $(REC_H)

$(REC_H): $(FW)/record_inputs.py $(HOST_LIB_DIR)/libph15.so | $(REPLAY)
	$(HOSTPY) $(FW)/record_inputs.py --header $(REC_H) --npz $(REC_NPZ)

$(REPLAY)/replay_m4f.elf: $(QEMU_SRCS) $(FW)/qemu/semihost.h $(FW)/qemu/replay_common.h $(REC_H) $(OUT)/m4f/libph15.a \
                          $(FW)/examples/cortexm.ld
	$(CC) $(ARCH_m4f) $(DEFS_m4f) -std=c99 -O2 $(APPWARN) $(INCLUDES) -I$(REPLAY) \
	  -I$(FW)/qemu -nostartfiles -Wl,--gc-sections -Wl,-T,$(FW)/examples/cortexm.ld \
	  -Wl,-Map,$(REPLAY)/replay_m4f.map $(QEMU_SRCS) $(OUT)/m4f/libph15.a -lm -lc -lgcc -o $@

# the bare-metal example itself, stopping after 200 SysTick periods (semihosting)
$(REPLAY)/baremetal_isr_qemu.elf: $(FW)/examples/baremetal_isr.c $(OUT)/m4f/libph15.a \
                                  $(FW)/examples/cortexm.ld | $(REPLAY)
	$(CC) $(ARCH_m4f) $(DEFS_m4f) -std=c99 -O2 $(APPWARN) $(INCLUDES) -DPH15_EXAMPLE_QEMU \
	  -nostartfiles -Wl,--gc-sections -Wl,-T,$(FW)/examples/cortexm.ld \
	  $< $(OUT)/m4f/libph15.a -lm -lc -lgcc -o $@

qemu-images: $(REPLAY)/replay_m4f.elf $(REPLAY)/baremetal_isr_qemu.elf

qemu-test: qemu-images
	$(HOSTPY) $(FW)/compare_qemu.py --elf $(REPLAY)/replay_m4f.elf --npz $(REC_NPZ) --qemu $(QEMU) \
	  --timeout $(QEMU_TIMEOUT) --budgets $(BUDGETS)

# --- per-step cost (QEMU -icount instruction counts, both targets) ---------------------
# qemu/cost_main.c replays the same recorded inputs and times every ph15_step call, the trig
# floor and the fused dynamics call with SysTick; qemu/cost_cal.S holds the calibration
# loops and the empty callees. cost_qemu.py runs both images with -icount (deterministic)
# and writes cost.md / cost.json. QEMU counts instructions, not cycles: see firmware/README.md.

COST_SRCS  := $(FW)/qemu/cost_main.c $(FW)/qemu/cost_cal.S $(FW)/qemu/startup_mps2.c
COST_SHIFT ?= 10
COST_ARGS  ?=

define cost_rules
$(REPLAY)/cost_$(1).elf: $(COST_SRCS) $(FW)/qemu/semihost.h $(FW)/qemu/replay_common.h $(REC_H) $(OUT)/$(1)/libph15.a \
                         $(FW)/examples/cortexm.ld
	$(CC) $(ARCH_$(1)) $(DEFS_$(1)) -std=c99 -O2 $(APPWARN) $(INCLUDES) -I$(REPLAY) \
	  -I$(FW)/qemu -nostartfiles -Wl,--gc-sections -Wl,-T,$(FW)/examples/cortexm.ld \
	  -Wl,-Map,$(REPLAY)/cost_$(1).map $(COST_SRCS) $(OUT)/$(1)/libph15.a -lm -lc -lgcc -o $$@
endef
$(foreach t,$(TARGETS),$(eval $(call cost_rules,$(t))))

cost-images: $(foreach t,$(TARGETS),$(REPLAY)/cost_$(t).elf)

cost: cost-images
	$(HOSTPY) $(FW)/cost_qemu.py --dir $(REPLAY) --npz $(REC_NPZ) --qemu $(QEMU) \
	  --objdump $(OBJDUMP) --shift $(COST_SHIFT) --timeout $(QEMU_TIMEOUT) --out $(OUT) \
	  $(COST_ARGS)

$(REPLAY):
	mkdir -p $@

clean:
	rm -rf $(OUT)
