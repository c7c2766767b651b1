# The gym (issue 4): docs/gym.md's case study and the block scenario.
#
#   make gym    build sbik-gym, run the paper, safe, hyst and smooth modes and the block
#               scenario into $(BUILD)/gym/ (CSV, summary, SVG figures) and print
#               the summaries; then the Panda scenario (docs/panda.md) into
#               $(BUILD)/gym/panda*, safe and smooth, and the clutter scenario
#               (docs/clutter.md, both modes) into $(BUILD)/gym/clutter-*. Needs
#               only a C compiler and make.

GYM_SRC := $(GYM_ARM) tools/gym/run.c tools/gym/csv.c tools/gym/svg.c tools/gym/figures.c
GYM_OUT := $(BUILD)/gym

# sbik-gym links the planar arm fixture and the capsule tables
# (mk/fixtures.mk) beside its own files.
TOOL_EXTRA_gym = $(GYM_ARM) $(CAPSULES)

# The test links everything of the tool but its main.
TEST_EXTRA_test_gym := $(GYM_SRC)
# The smooth mode's test replays CSV rows through sbik-solve's runner.
TEST_EXTRA_test_smooth = $(GYM_SRC) $(SOLVE_SRC)


.PHONY: gym
gym: $(BUILD)/sbik-gym
	@mkdir -p $(GYM_OUT)
	@set -e; for m in paper safe hyst smooth; do \
	  $(BUILD)/sbik-gym --mode $$m --csv $(GYM_OUT)/$$m.csv --summary $(GYM_OUT)/$$m.txt \
	    --svg $(GYM_OUT)/$$m; \
	  cat $(GYM_OUT)/$$m.txt; echo; \
	done
	@$(BUILD)/sbik-gym --scenario block --mode safe --csv $(GYM_OUT)/block.csv \
	  --summary $(GYM_OUT)/block.txt --svg $(GYM_OUT)/block
	@cat $(GYM_OUT)/block.txt
	@echo; $(BUILD)/sbik-gym --scenario panda --csv $(GYM_OUT)/panda.csv \
	  --summary $(GYM_OUT)/panda.txt --svg $(GYM_OUT)/panda
	@cat $(GYM_OUT)/panda.txt
	@echo; $(BUILD)/sbik-gym --scenario panda --mode smooth --csv $(GYM_OUT)/panda-smooth.csv \
	  --summary $(GYM_OUT)/panda-smooth.txt --svg $(GYM_OUT)/panda-smooth
	@cat $(GYM_OUT)/panda-smooth.txt
	@set -e; for m in safe smooth; do echo; \
	  $(BUILD)/sbik-gym --scenario clutter --mode $$m --csv $(GYM_OUT)/clutter-$$m.csv \
	    --summary $(GYM_OUT)/clutter-$$m.txt --svg $(GYM_OUT)/clutter-$$m; \
	  cat $(GYM_OUT)/clutter-$$m.txt; done
	@echo; echo "CSV, summaries and SVG figures in $(GYM_OUT)/ (open $(GYM_OUT)/safe/arm.svg)"

# The Panda's smooth mode (issue 13): its run and summary (PANDA_SRC: mk/chain.mk).
TEST_EXTRA_test_panda_smooth = $(PANDA_SRC)

# The figures' layout check (issue 21): every figure of the gym and the Panda.
TEST_EXTRA_test_figures = $(GYM_SRC) $(PANDA_SRC) tools/gym/panda_figures.c

# The clutter scenario (issue 21, docs/clutter.md): its run, summary and
# figures, recomputed with the test's own geometry.
CLUTTER_SRC = tools/gym/clutter.c tools/gym/clutter_run.c $(CAPSULES) $(PANDA_SRC)
TEST_EXTRA_test_clutter = $(CLUTTER_SRC) tools/gym/clutter_figures.c tools/gym/svg.c \
                          tools/gym/figures.c tools/gym/run.c
# ... and under issue 20's method stage (docs/method.md's clutter section).
TEST_EXTRA_test_clutter_method = $(CLUTTER_SRC)
