# firmware/: cross build for Cortex-M4.  For now the shared protocol
# (common/sf_proto.c, common/sf_crc8.c) and what exists of the controller core,
# built as the firmware will build them, to prove they need no floating point
# and no heap; the ports and satctl.elf come with the firmware issue.

# ---- the controller core (host objects for the tests, cross objects for the checks)
FW_CORE_SRC := firmware/core/fw_scale.c firmware/core/fw_osc.c firmware/core/fw_zc.c \
               firmware/core/fw_ctl.c firmware/core/fw_app.c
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
ARM_ARCH := -mcpu=cortex-m4 -mthumb -mgeneral-regs-only
ARM_CFLAGS := $(CSTD) $(WARN) -Os -g -ffunction-sections -fdata-sections -ffreestanding $(ARM_ARCH)

ARM_PROTO_OBJ := $(COMMON_CORE_SRC:%.c=$(BUILD)/arm/%.o) $(ARM_FW_CORE_OBJ)
ARM_PROTO_LIB := $(BUILD)/arm/libfwcore.a

$(BUILD)/arm/%.o: %.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(CPPFLAGS) $(ARM_CFLAGS) $(DEPFLAGS) -c $< -o $@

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
