# The two commands of the README. Both install what is missing (Debian 12, as
# root), configure with CMake presets (Ninja, ccache), build Release, then:
#   make run   — runs `vgrasp run` on the embedded default scenario
#   make test  — runs every test with ctest (GUI tests under Xvfb)
# A second run installs nothing and rebuilds only what changed.

PRESET      ?= release
BUILD_DIR   := build/$(PRESET)
PACKAGES    := cmake g++ ninja-build ccache pkg-config \
               qtbase5-dev libqt5opengl5-dev libqt5charts5-dev \
               libvtk9-dev libvtk9-qt-dev \
               libopencv-dev libeigen3-dev libceres-dev libyaml-cpp-dev \
               libgtest-dev libgmock-dev libbenchmark-dev \
               nlohmann-json3-dev libcli11-dev \
               xvfb xauth opencv-doc \
               liburdfdom-dev liborocos-kdl-dev \
               libmujoco-dev libgl-dev libqhull-dev \
               cyclonedds-dev cyclonedds-tools \
               slurm-wlm munge \
               clang libfuzzer-14-dev libclang-rt-14-dev
XVFB        := xvfb-run -a -s "-screen 0 1280x1024x24"

.PHONY: run test deps configure build benchmarks clean

run: build
	$(BUILD_DIR)/bin/vgrasp run

test: build
	$(XVFB) ctest --preset $(PRESET) -j2 --output-on-failure

benchmarks: build
	cmake --build $(BUILD_DIR) --target benchmarks

deps:
	@missing=$$(for p in $(PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing Debian packages:" $$missing; \
	  SUDO=; [ "$$(id -u)" -eq 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q --no-install-recommends $$missing; \
	else echo "All Debian packages present."; fi

$(BUILD_DIR)/build.ninja: | deps
	cmake --preset $(PRESET)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR)

clean:
	rm -rf $(BUILD_DIR)
