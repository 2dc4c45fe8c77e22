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

# Ray-cast the Stanford bunny (N·V shading) into out/bunny.png.
demo: build
	@mkdir -p out
	@$(BUILD)/tools/zrak/zrak render scenes/bunny/bun_zipper.ply -o out/bunny.png --size 1024x1024

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
