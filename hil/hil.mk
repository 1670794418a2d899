# hil/: the vcan harness: hil/run, its helpers, the operator tool.
HIL_SRC := hil/uml_launch.c hil/uml_insmod.c
HIL_ALL := $(BUILD)/uml-launch $(BUILD)/uml-insmod

$(BUILD)/uml-launch: hil/uml_launch.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $<

$(BUILD)/uml-insmod: hil/uml_insmod.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $<

# The operator's node: one CTRL_MODE by hand, a live decoded view, the harness's scenario player and logger.
SFOP := $(BUILD)/sfop
HIL_SRC += hil/sfop.c hil/op_auth.c
HIL_ALL += $(SFOP)
$(BUILD)/hil/sfop.o: CPPFLAGS += -Ifirmware/core -Ifirmware/port
$(SFOP): $(BUILD)/hil/sfop.o $(BUILD)/hil/op_auth.o $(BUILD)/hil/scenario.o $(COMMON_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ -lcrypto -lm

# The scenario language, read in one place (hil/scenario.h): sfop links it, the scripts ask this tool.
HIL_SCENARIO := $(BUILD)/hil-scenario
HIL_SRC += hil/scenario.c hil/scenario_tool.c
HIL_ALL += $(HIL_SCENARIO)
$(HIL_SCENARIO): $(BUILD)/hil/scenario_tool.o $(BUILD)/hil/scenario.o $(COMMON_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ -lm

# How late a sleeper wakes (make bench, in the guest): the floor under the real-time plant's figures.
HIL_JITTER := $(BUILD)/hil-jitter
HIL_SRC += hil/jitter.c
HIL_ALL += $(HIL_JITTER)
$(HIL_JITTER): hil/jitter.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $<

# A recorded run's inputs into a firmware node, its answers compared byte for byte (hil/loop --firmware elf).
HIL_FEED := $(BUILD)/hil-feed
HIL_SRC += hil/feed.c
HIL_ALL += $(HIL_FEED)
$(HIL_FEED): $(BUILD)/hil/feed.o $(COMMON_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ -lm

# A node without the operator's key: unsigned, replayed and forged commands (hil/scenarios/attack).
HIL_ROGUE := $(BUILD)/hil-rogue
HIL_SRC += hil/rogue.c
HIL_ALL += $(HIL_ROGUE)
$(HIL_ROGUE): $(BUILD)/hil/rogue.o $(COMMON_OBJ)
	$(CC) $(CFLAGS) -o $@ $^ -lm
