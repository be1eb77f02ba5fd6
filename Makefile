# peribeam: the two commands of the README.
#   make demo   installs what is missing, builds, runs the default scene, says where results went
#   make test   installs what is missing, builds, runs every test (ctest: unit, verification, regression)
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_SCENE ?= share/scenes/ibeam_l9.yaml
DEMO_OUT ?= results/demo

.PHONY: all deps configure build demo test bench clean

all: build

deps:
	@tools/scripts/install_deps.sh

configure: deps
	@if [ ! -f $(BUILD)/build.ninja ]; then cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release; fi

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/tools/peribeam run $(DEMO_SCENE) -o $(DEMO_OUT)
	@echo "demo results: $(DEMO_OUT)/results.json (resolved scene: $(DEMO_OUT)/scene.resolved.yaml)"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
