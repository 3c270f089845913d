# canny_planner: two commands.
#   make demo   build, then plan on the embedded default robot and scene
#   make test   build, then run every unit test and rostest suite
# Both install the Debian packages in config/debian-packages.txt that are
# missing (apt-get update only when something must be installed).

SHELL := /bin/bash
ROOT := $(CURDIR)
WS := $(ROOT)/build
BUILD := $(WS)/build
DEVEL := $(WS)/devel
JOBS ?= 2
# catkin needs the system Python (with catkin_pkg), not a pyenv python3.
export PATH := /usr/bin:/bin:$(PATH)
CATKIN := catkin_make -C $(WS) --source $(ROOT) -j$(JOBS) \
  -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3
ROSENV := source $(DEVEL)/setup.bash &&

.PHONY: all deps build test demo bench core-test clean help

all: build

help:
	@echo "make demo | make test | make bench [QUICK=1] | make clean"

deps:
	@bash scripts/install_deps.sh config/debian-packages.txt

# The devel space's Python folder must exist before catkin's first configure:
# catkin snapshots PYTHONPATH for the tests then, and leaves out missing folders.
build: deps
	@mkdir -p $(WS) $(DEVEL)/lib/python3/dist-packages && touch $(WS)/CATKIN_IGNORE
	$(CATKIN)

# Builds the test executables, runs every gtest and rostest, gates on
# catkin_test_results and prints "N passed, M failed" as the last line.
test: build
	@rm -rf $(BUILD)/test_results
	$(CATKIN) tests
	-$(CATKIN) run_tests
	@bash scripts/test_summary.sh $(BUILD)/test_results

demo: build
	@$(ROSENV) bash scripts/demo.sh

bench: build
	@$(ROSENV) bash scripts/bench.sh $(if $(QUICK),--quick,)

# Reliability (docs/reliability.md). fuzz: libFuzzer targets, FUZZ_TIME s each;
# sanitize: the core unit tests under ASan + UBSan; soak: the full soak test
# (SOAK_TIME s of load; make test runs a 45 s version).
.PHONY: fuzz sanitize soak
FUZZ_TIME ?= 60
SOAK_TIME ?= 480
fuzz: deps
	@WS=$(WS) FUZZ_TIME=$(FUZZ_TIME) JOBS=$(JOBS) bash scripts/fuzz.sh

sanitize: deps
	@JOBS=$(JOBS) bash scripts/sanitize.sh

soak: build
	@$(ROSENV) rostest canny_tests soak.test duration:=$(SOAK_TIME) time_limit:=$$(( $(SOAK_TIME) + 120 )) \
	  report:=$(WS)/soak_report.json && cat $(WS)/soak_report.json

clean:
	rm -rf $(WS)
