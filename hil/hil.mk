# hil/: the vcan harness.  For now the two helpers of hil/uml-run.
HIL_SRC := hil/uml_launch.c hil/uml_insmod.c
HIL_ALL := $(BUILD)/uml-launch $(BUILD)/uml-insmod

$(BUILD)/uml-launch: hil/uml_launch.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $<

$(BUILD)/uml-insmod: hil/uml_insmod.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $<
