# common/: the CAN protocol shared by plant and firmware.

# Portable part (the firmware links it too): integer only, no OS.
COMMON_CORE_SRC := common/sf_crc8.c common/sf_proto.c common/sf_secoc.c
# Host-only part: SocketCAN, candump logs, DBC writer.
COMMON_HOST_SRC := common/sf_socketcan.c common/sf_canlog.c common/sf_dbc.c common/sf_keystore.c common/sf_lines.c
COMMON_SRC      := $(COMMON_CORE_SRC) $(COMMON_HOST_SRC)

COMMON_OBJ       := $(COMMON_SRC:%.c=$(BUILD)/%.o)
COMMON_CORE_OBJ     := $(COMMON_CORE_SRC:%.c=$(BUILD)/%.o)
COMMON_CORE_SAN_OBJ := $(COMMON_CORE_SRC:%.c=$(BUILD)/san/%.o)
COMMON_SAN_OBJ   := $(COMMON_SRC:%.c=$(BUILD)/san/%.o)
COMMON_UBSAN_OBJ := $(COMMON_SRC:%.c=$(BUILD)/ubsan/%.o)

SF_DBCGEN := $(BUILD)/sf-dbcgen
COMMON_ALL := $(COMMON_OBJ) $(SF_DBCGEN)

$(SF_DBCGEN): $(BUILD)/common/sf_dbcgen.o $(COMMON_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ -lm

dbc: $(SF_DBCGEN)
	$(SF_DBCGEN) > common/satflutter.dbc
	@echo "wrote common/satflutter.dbc"
