# plant/: the wing simulator wingsim.
PLANT_PKGS := inih lapacke openblas fftw3
PLANT_CFLAGS = $(shell pkg-config --cflags $(PLANT_PKGS) 2>/dev/null) -D_GNU_SOURCE -fopenmp
PLANT_LIBS   = $(shell pkg-config --libs $(PLANT_PKGS) 2>/dev/null) -fopenmp -lm

# The library part (everything but main), linked by wingsim and the tests, in the order data flows:
# the wing's description, the structure, the air, the two coupled, what is read off runs, the controller,
# the flight loop with its stages.
PLANT_DIRS    := wing structure numerics aero coupling analysis control sim commands
PLANT_INC     := $(PLANT_DIRS:%=-Iplant/%)
PLANT_LIB_SRC := plant/wing/wing_config.c plant/wing/airfoil.c \
                 plant/structure/beam.c \
                 plant/numerics/linalg.c plant/numerics/hamming.c plant/numerics/rng.c \
                 plant/aero/vortex.c plant/aero/vortex_far.c plant/aero/vortex_far_kernels.c plant/aero/theodorsen.c plant/aero/uvlm.c plant/aero/steady.c plant/aero/vtk.c \
                 plant/coupling/transfer.c plant/coupling/aeroelastic.c \
                 plant/analysis/flutter.c plant/analysis/spectrum.c plant/analysis/pk.c plant/analysis/vg.c plant/analysis/linear.c \
                 plant/control/refctl.c plant/control/can_node.c \
                 plant/sim/sim.c plant/sim/sensor.c plant/sim/actuator.c plant/sim/turbulence.c plant/sim/disturbance.c \
                 plant/sim/controllers.c plant/sim/record.c \
                 plant/commands/cli.c
PLANT_CLI_SRC := $(addprefix plant/commands/,cmd_modes.c cmd_steady.c cmd_run.c cmd_flutter.c cmd_sweep.c cmd_lift.c \
                 cmd_replay.c cmd_fft.c cmd_step.c cmd_vg.c wake_png.c wingsim.c)

# The protocol, the SocketCAN socket and the candump log: the plant's CAN node (can_node.c) and replay;
# and the firmware's command receiver, through which replay takes the commands the firmware took.
PLANT_COMMON_SRC  := common/sf_crc8.c common/sf_proto.c common/sf_socketcan.c common/sf_canlog.c \
                     common/sf_secoc.c common/sf_keystore.c common/sf_lines.c \
                     firmware/core/fw_aes.c firmware/core/fw_cmac.c firmware/core/fw_auth.c
PLANT_LIB_OBJ     := $(PLANT_LIB_SRC:%.c=$(BUILD)/%.o) $(PLANT_COMMON_SRC:%.c=$(BUILD)/%.o)
PLANT_LIB_SAN_OBJ := $(PLANT_LIB_SRC:%.c=$(BUILD)/san/%.o) $(PLANT_COMMON_SRC:%.c=$(BUILD)/san/%.o)
$(BUILD)/plant/commands/cmd_replay.o $(BUILD)/san/plant/commands/cmd_replay.o: CPPFLAGS += -Ifirmware/core
WINGSIM := $(BUILD)/wingsim
PLANT_ALL := $(WINGSIM)

$(BUILD)/plant/%.o $(BUILD)/san/plant/%.o $(BUILD)/ubsan/plant/%.o: CFLAGS += $(PLANT_CFLAGS)
$(BUILD)/plant/%.o $(BUILD)/san/plant/%.o $(BUILD)/ubsan/plant/%.o: CPPFLAGS += $(PLANT_INC)

$(WINGSIM): $(PLANT_CLI_SRC:%.c=$(BUILD)/%.o) $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)

# The Biot-Savart kernel: -O3 and the two flags that let its selects and
# square roots vectorise.  Neither changes a result: nothing here reads errno
# or unmasks floating-point traps (no -ffast-math: sums keep their order).
$(BUILD)/plant/aero/vortex.o $(BUILD)/san/plant/aero/vortex.o $(BUILD)/plant/aero/vortex_far.o \
$(BUILD)/san/plant/aero/vortex_far.o $(BUILD)/plant/aero/vortex_far_kernels.o \
$(BUILD)/san/plant/aero/vortex_far_kernels.o: CFLAGS += -O3 -fno-math-errno -fno-trapping-math -ffp-contract=fast

BENCH_COUPLED := $(BUILD)/bench-coupled
$(BENCH_COUPLED): $(BUILD)/plant/bench/bench_coupled.o $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)

BENCH_UVLM := $(BUILD)/bench-uvlm
$(BENCH_UVLM): $(BUILD)/plant/bench/bench_uvlm.o $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)

# The closed-form references the validation and the suites compare against (plant/bench/classics.h).
PLANT_REF_OBJ     := $(BUILD)/plant/bench/classics.o
PLANT_REF_SAN_OBJ := $(BUILD)/san/plant/bench/classics.o

VALIDATE := $(BUILD)/validate
$(VALIDATE): $(BUILD)/plant/bench/validate.o $(PLANT_REF_OBJ) $(PLANT_LIB_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ $(PLANT_LIBS)
