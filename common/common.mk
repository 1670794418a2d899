# common/: the CAN protocol shared by plant and firmware.

# Portable part (the firmware links it too): integer only, no OS.
COMMON_CORE_SRC := common/sf_crc8.c common/sf_proto.c
# Host-only part: SocketCAN, candump logs, DBC writer.
COMMON_HOST_SRC := common/sf_socketcan.c common/sf_canlog.c common/sf_dbc.c
COMMON_SRC      := $(COMMON_CORE_SRC) $(COMMON_HOST_SRC)

COMMON_OBJ       := $(COMMON_SRC:%.c=$(BUILD)/%.o)
COMMON_SAN_OBJ   := $(COMMON_SRC:%.c=$(BUILD)/san/%.o)
COMMON_UBSAN_OBJ := $(COMMON_SRC:%.c=$(BUILD)/ubsan/%.o)

SF_DBCGEN := $(BUILD)/sf-dbcgen
COMMON_ALL := $(COMMON_OBJ) $(SF_DBCGEN)

$(SF_DBCGEN): $(BUILD)/common/sf_dbcgen.o $(COMMON_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ -lm

dbc: $(SF_DBCGEN)
	$(SF_DBCGEN) > common/satflutter.dbc
	@echo "wrote common/satflutter.dbc"

# ---- make check ---------------------------------------------------------------
CHECK_SRC := $(COMMON_SRC) common/sf_dbcgen.c hil/uml_launch.c hil/uml_insmod.c
FUZZ_SECONDS := 30

.PHONY: check-cppcheck check-tidy check-fuzz
check-cppcheck: $(DEPS_STAMP)
	cppcheck --quiet --error-exitcode=1 --std=c11 --enable=warning,style,performance,portability \
	    --inline-suppr --suppress=missingIncludeSystem -Icommon $(CHECK_SRC)

check-tidy: $(DEPS_STAMP)
	clang-tidy --quiet $(CHECK_SRC) -- $(CPPFLAGS) -std=c11 -D_GNU_SOURCE

$(BUILD)/fuzz/fuzz_unpack: tests/fuzz/fuzz_unpack.c $(COMMON_CORE_SRC) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	clang -std=c11 -g -O1 -Icommon -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -o $@ $^

check-fuzz: $(BUILD)/fuzz/fuzz_unpack
	@mkdir -p $(BUILD)/fuzz/corpus
	$(BUILD)/fuzz/fuzz_unpack -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 $(BUILD)/fuzz/corpus
