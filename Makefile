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

# Render the showcase scene (scenes/showcase/showcase.json) into out/showcase.png, then run
# the terrain demo: in a window when there is a display, else 60 headless frames into
# out/terrain/ with their FPS.
demo: build
	@mkdir -p out
	@$(BUILD)/tools/zrak/zrak render scenes/showcase/showcase.json -o out/showcase.png
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then \
	  $(BUILD)/demos/zrak-terrain; \
	else \
	  echo "no display: the terrain demo headless (a window needs DISPLAY)"; \
	  $(BUILD)/demos/zrak-terrain --headless --frames 60 --out out/terrain; \
	fi

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
