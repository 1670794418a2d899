# plant/: the wing simulator wingsim.
PLANT_PKGS := inih lapacke openblas fftw3
PLANT_CFLAGS = $(shell pkg-config --cflags $(PLANT_PKGS) 2>/dev/null) -D_GNU_SOURCE -fopenmp
PLANT_LIBS   = $(shell pkg-config --libs $(PLANT_PKGS) 2>/dev/null) -fopenmp -lm

# The library part (everything but main), linked by wingsim and the tests.
PLANT_LIB_SRC := plant/linalg.c plant/airfoil.c plant/wing_config.c plant/beam.c plant/vortex.c plant/vortex_far.c plant/uvlm.c \
                 plant/hamming.c plant/transfer.c plant/aeroelastic.c plant/flutter.c plant/refctl.c \
                 plant/steady.c plant/vtk.c plant/cli.c plant/classics.c plant/can_node.c plant/spectrum.c
PLANT_CLI_SRC := plant/cmd_modes.c plant/cmd_steady.c plant/cmd_run.c plant/cmd_flutter.c plant/cmd_sweep.c plant/cmd_lift.c plant/cmd_replay.c plant/cmd_fft.c \
                 plant/wingsim.c

# The protocol, the SocketCAN socket and the candump log: the plant's CAN node (can_node.c) and replay.
PLANT_COMMON_SRC  := common/sf_crc8.c common/sf_proto.c common/sf_socketcan.c common/sf_canlog.c
PLANT_LIB_OBJ     := $(PLANT_LIB_SRC:%.c=$(BUILD)/%.o) $(PLANT_COMMON_SRC:%.c=$(BUILD)/%.o)
PLANT_LIB_SAN_OBJ := $(PLANT_LIB_SRC:%.c=$(BUILD)/san/%.o) $(PLANT_COMMON_SRC:%.c=$(BUILD)/san/%.o)
WINGSIM := $(BUILD)/wingsim
PLANT_ALL := $(WINGSIM)

$(BUILD)/plant/%.o $(BUILD)/san/plant/%.o $(BUILD)/ubsan/plant/%.o: CFLAGS += $(PLANT_CFLAGS)
$(BUILD)/plant/%.o $(BUILD)/san/plant/%.o $(BUILD)/ubsan/plant/%.o: CPPFLAGS += -Iplant

$(WINGSIM): $(PLANT_CLI_SRC:%.c=$(BUILD)/%.o) $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)

# The Biot-Savart kernel: -O3 and the two flags that let its selects and
# square roots vectorise.  Neither changes a result: nothing here reads errno
# or unmasks floating-point traps (no -ffast-math: sums keep their order).
$(BUILD)/plant/vortex.o $(BUILD)/san/plant/vortex.o $(BUILD)/plant/vortex_far.o $(BUILD)/san/plant/vortex_far.o: CFLAGS += -O3 -fno-math-errno -fno-trapping-math -ffp-contract=fast

BENCH_COUPLED := $(BUILD)/bench-coupled
$(BENCH_COUPLED): $(BUILD)/plant/bench/bench_coupled.o $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)

BENCH_UVLM := $(BUILD)/bench-uvlm
$(BENCH_UVLM): $(BUILD)/plant/bench/bench_uvlm.o $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)

VALIDATE := $(BUILD)/validate
$(VALIDATE): $(BUILD)/plant/bench/validate.o $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)
