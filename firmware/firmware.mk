# firmware/: cross build for Cortex-M4.  For now the shared protocol
# (common/sf_proto.c, common/sf_crc8.c) and what exists of the controller core,
# built as the firmware will build them, to prove they need no floating point
# and no heap; the ports and satctl.elf come with the firmware issue.

# ---- the controller core (host objects for the tests, cross objects for the checks)
FW_CORE_SRC := firmware/core/fw_scale.c firmware/core/fw_osc.c firmware/core/fw_zc.c firmware/core/fw_env.c \
               firmware/core/fw_ctl.c firmware/core/fw_app.c \
               firmware/core/fw_aes.c firmware/core/fw_cmac.c firmware/core/fw_auth.c
FW_CORE_OBJ     := $(FW_CORE_SRC:%.c=$(BUILD)/%.o)
FW_CORE_SAN_OBJ := $(FW_CORE_SRC:%.c=$(BUILD)/san/%.o)
ARM_FW_CORE_OBJ := $(FW_CORE_SRC:%.c=$(BUILD)/arm/%.o)

$(BUILD)/firmware/%.o $(BUILD)/san/firmware/%.o $(BUILD)/arm/firmware/%.o: CPPFLAGS += -Ifirmware/core -Ifirmware/port

# ---- the ports: shared loop and configuration, then one main per platform
FW_PORT_SRC := firmware/port/fw_main.c firmware/port/fw_config.c
FW_PORT_OBJ := $(FW_PORT_SRC:%.c=$(BUILD)/%.o)

# Linux: build/satctl --can IFACE (SocketCAN through common/sf_socketcan.c)
SATCTL := $(BUILD)/satctl
$(SATCTL): $(BUILD)/firmware/port/linux/fw_port_linux.o $(FW_PORT_OBJ) $(FW_CORE_OBJ) $(COMMON_OBJ)
	$(CC) $(CFLAGS) -o $@ $^
FW_ALL := $(SATCTL)

ARM_CC   := arm-none-eabi-gcc
ARM_AR   := arm-none-eabi-ar
ARM_NM   := arm-none-eabi-nm
ARM_SIZE := arm-none-eabi-size
ARM_OBJDUMP := arm-none-eabi-objdump
ARM_ARCH := -mcpu=cortex-m4 -mthumb -mgeneral-regs-only
ARM_CFLAGS := $(CSTD) $(WARN) -Os -g -ffunction-sections -fdata-sections -ffreestanding $(ARM_ARCH) \
              -fcallgraph-info=su

ARM_PROTO_OBJ := $(COMMON_CORE_SRC:%.c=$(BUILD)/arm/%.o) $(ARM_FW_CORE_OBJ)
ARM_PROTO_LIB := $(BUILD)/arm/libfwcore.a

$(BUILD)/arm/%.o: %.c $(BUILD_FRAGMENTS) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(CPPFLAGS) $(ARM_CFLAGS) $(DEPFLAGS) -c $< -o $@ -dumpbase $(basename $@)

# ---- build/arm/satctl.elf (CAN1) and build/arm/satctl-slcan.elf (SLCAN over USART1): the STM32F405 board
# (port/cortex-m) under either transport, budgets checked
FW_FLASH_BUDGET := 20480
FW_RAM_BUDGET   := 1536
FW_STACK_BUDGET := 512
ARM_BOARD_SRC := firmware/port/cortex-m/startup_stm32f4.c firmware/port/cortex-m/board_stm32f4.c \
                 firmware/port/cortex-m/board_keys.c
ARM_BXCAN_SRC := firmware/port/cortex-m/port_bxcan.c firmware/port/cortex-m/bxcan.c firmware/port/cortex-m/can_queue.c
ARM_SLCAN_SRC := firmware/port/cortex-m/port_slcan.c firmware/port/cortex-m/usart.c firmware/port/cortex-m/byte_ring.c \
                 firmware/port/slcan/slcan.c
ARM_COMMON_OBJ := $(ARM_BOARD_SRC:%.c=$(BUILD)/arm/%.o) $(FW_PORT_SRC:%.c=$(BUILD)/arm/%.o) \
                  $(COMMON_CORE_SRC:%.c=$(BUILD)/arm/%.o) $(ARM_FW_CORE_OBJ)
ARM_ELF_OBJ := $(ARM_COMMON_OBJ) $(ARM_BXCAN_SRC:%.c=$(BUILD)/arm/%.o)
ARM_SLCAN_ELF_OBJ := $(ARM_COMMON_OBJ) $(ARM_SLCAN_SRC:%.c=$(BUILD)/arm/%.o)
ARM_ELF := $(BUILD)/arm/satctl.elf
ARM_SLCAN_ELF := $(BUILD)/arm/satctl-slcan.elf
ARM_LDSCRIPT := firmware/port/cortex-m/stm32f405.ld
# No heap: malloc and friends are wrapped and no wrapper exists, so any use fails to link.
ARM_NO_HEAP := -Wl,--wrap=malloc -Wl,--wrap=free -Wl,--wrap=calloc -Wl,--wrap=realloc
ARM_LINK := $(ARM_CC) $(ARM_ARCH) -nostartfiles --specs=nano.specs -Wl,--gc-sections $(ARM_NO_HEAP) -T $(ARM_LDSCRIPT)
$(BUILD)/arm/firmware/port/cortex-m/%.o: CPPFLAGS += -Ifirmware/port/cortex-m -Ifirmware/port/slcan
$(BUILD)/arm/firmware/port/%.o: CPPFLAGS += -Ifirmware/port

$(ARM_ELF): $(ARM_ELF_OBJ) $(ARM_LDSCRIPT)
	$(ARM_LINK) -Wl,-Map=$(BUILD)/arm/satctl.map -o $@ $(ARM_ELF_OBJ)

$(ARM_SLCAN_ELF): $(ARM_SLCAN_ELF_OBJ) $(ARM_LDSCRIPT)
	$(ARM_LINK) -Wl,-Map=$(BUILD)/arm/satctl-slcan.map -o $@ $(ARM_SLCAN_ELF_OBJ)

# The template port must keep compiling: it is the contract's executable form.
ARM_TEMPLATE_OBJ := $(BUILD)/arm/firmware/port/template/fw_port_template.o

# Each ELF: no floating point, no heap, and inside the flash, RAM and stack budgets.
ARM_NO_FLOAT_RE := ' (__aeabi_(d|f)[a-z0-9]+|__aeabi_[a-z0-9]*2[df]|malloc|_sbrk)$$'
define ARM_ELF_CHECK
	@if $(ARM_NM) $(1) | grep -E $(ARM_NO_FLOAT_RE); then \
	    echo "firmware: $(notdir $(1)) links floating point or the heap (above)" >&2; exit 1; \
	fi
	@$(PYTHON) firmware/tools/fw_budget.py $(1) $(ARM_SIZE) $(ARM_OBJDUMP) $(FW_FLASH_BUDGET) $(FW_RAM_BUDGET) \
	    $(FW_STACK_BUDGET) $(2:%.o=%.ci)
endef

.PHONY: firmware-elf-check
firmware-elf-check: $(ARM_ELF) $(ARM_SLCAN_ELF) $(ARM_TEMPLATE_OBJ)
	$(call ARM_ELF_CHECK,$(ARM_ELF),$(ARM_ELF_OBJ))
	$(call ARM_ELF_CHECK,$(ARM_SLCAN_ELF),$(ARM_SLCAN_ELF_OBJ))

$(ARM_PROTO_LIB): $(ARM_PROTO_OBJ)
	rm -f $@
	$(ARM_AR) rcs $@ $^

# Fails when the protocol or the controller core pulls in soft-float helpers or the heap.
.PHONY: firmware-proto-check
firmware-proto-check: $(ARM_PROTO_LIB)
	@if $(ARM_NM) $(ARM_PROTO_LIB) | grep -E ' U (__aeabi_(d|f)[a-z0-9]+|__aeabi_[a-z0-9]*2[df]|malloc|free|calloc|realloc)$$'; then \
	    echo "firmware: protocol or core needs floating point or the heap (above)" >&2; exit 1; \
	fi
	@$(ARM_SIZE) -t $(ARM_PROTO_OBJ) | tail -n 1 | awk '{print "firmware: protocol + core for Cortex-M4: text " $$1 " B, data " $$2 " B, bss " $$3 " B; no float, no heap"}'

# ---- processor-in-the-loop: tests/firmware/pil on QEMU mps2-an386 (Cortex-M4), semihosting
# The host build prints the golden hashes into a header; the target build
# compares against it.  picolibc's semihost crt0 makes main's return value
# QEMU's exit status; the program's output arrives on QEMU's stderr.
PIL_HOST   := $(BUILD)/pil/pil-host
PIL_HEADER := $(BUILD)/pil/pil_expected.h
PIL_ELF    := $(BUILD)/arm/pil.elf
PIL_MEM    := -Wl,--defsym=__flash=0x00000000 -Wl,--defsym=__flash_size=0x400000 \
              -Wl,--defsym=__ram=0x20000000 -Wl,--defsym=__ram_size=0x400000
QEMU_M4    := qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
              -icount shift=0 -kernel

$(PIL_HOST): $(BUILD)/tests/firmware/pil/pil_main.o $(FW_CORE_OBJ) $(COMMON_CORE_OBJ)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $^

$(PIL_HEADER): $(PIL_HOST)
	$(PIL_HOST) --emit > $@.tmp && mv $@.tmp $@

$(BUILD)/arm/pil/pil_main.o: tests/firmware/pil/pil_main.c $(PIL_HEADER) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(CPPFLAGS) -Ifirmware/core -I$(BUILD)/pil $(CSTD) $(WARN) -O2 -g $(ARM_ARCH) \
	    --specs=picolibc.specs -c $< -o $@

$(PIL_ELF): $(BUILD)/arm/pil/pil_main.o $(ARM_PROTO_OBJ)
	$(ARM_CC) $(ARM_ARCH) --specs=picolibc.specs --oslib=semihost --crt0=semihost $(PIL_MEM) -T picolibc.ld \
	    -o $@ $^

.PHONY: pil-run fw-bench
pil-run: $(PIL_ELF)
	@echo "# pil: the firmware core on a Cortex-M4 (QEMU mps2-an386), compared with the host build"
	@timeout 300 $(QEMU_M4) $(PIL_ELF)

# Instructions per control step: exact, from a single-stepped trace of the PIL
# run; SysTick's 40-instruction ticks as a cross-check.  Bar: 600.
FW_STEP_BAR := 600
fw-bench: $(PIL_ELF) firmware-elf-check
	@echo "# firmware: the control step on a Cortex-M4 (QEMU mps2-an386, -icount shift=0)"
	@timeout 300 $(QEMU_M4) $(PIL_ELF) 2>&1 | grep '^fw_systick'
	@timeout 900 qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
	    -singlestep -d exec,nochain -D /dev/stdout -kernel $(PIL_ELF) 2>/dev/null \
	    | $(PYTHON) firmware/tools/fw_icount.py $(FW_STEP_BAR)
