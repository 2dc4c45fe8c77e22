# The README's two commands. Everything else is CMake (build/, Release, Ninja, ccache).
BUILD ?= build
JOBS  ?= $(shell nproc)

.PHONY: demo test build deps clean

deps:
	@bash tools/install-deps.sh

# Configure once; afterwards `cmake --build` re-configures by itself when a CMakeLists changes.
build: deps
	@test -f $(BUILD)/build.ninja || cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release
	@cmake --build $(BUILD) -j $(JOBS)

# Render the showcase scene (scenes/showcase/showcase.json) into out/showcase.png.
demo: build
	@mkdir -p out
	@$(BUILD)/tools/zrak/zrak render scenes/showcase/showcase.json -o out/showcase.png

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
