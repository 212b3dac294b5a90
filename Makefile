# The workspace's three commands. Each installs what is missing, builds in Release, then runs.
#   make demo   the main job: the stack headless, snapshots and a report under build/demo/
#   make test   every gtest and rostest; exits non-zero on any failure
#   make bench  every benchmark: BENCH lines on stdout, JSON under build/bench/
#   make bench-anchors  hexapod_perception beside ANYbotics elevation_mapping (built into build/anchors/)
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
SCRIPTS := src/launch_configs/scripts

.PHONY: setup build test demo bench bench-anchors clean catkin_make

setup:
	@bash src/launch_configs/setup/install_deps.sh

build: setup
	@bash $(SCRIPTS)/build.sh

test: build
	@bash $(SCRIPTS)/run_tests.sh

demo: build
	@bash $(SCRIPTS)/run_demo.sh

bench: build
	@bash $(SCRIPTS)/run_bench.sh

# Separate from bench: it builds third-party code (elevation_mapping and its dependencies) first.
bench-anchors: build
	@bash $(SCRIPTS)/bench_anchors.sh

# The same workspace also builds with catkin_make (into build_catkin/ and devel/).
catkin_make: setup
	@bash $(SCRIPTS)/build.sh --catkin-make

clean:
	rm -rf build install log build_catkin devel
