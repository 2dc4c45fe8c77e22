# The README's two commands. Everything else is CMake (build/, Release, Ninja, ccache).
BUILD ?= build
JOBS  ?= $(shell nproc)

.PHONY: demo test build deps clean test-sanitize fuzz fuzz-build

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

# ASan + UBSan (gcc) in a build of its own: every ctest test (host, [cl], CLI, demos) with
# undefined behaviour fatal and leaks checked. tests/sanitize/lsan.supp says what is suppressed
# and why. Configure + build + tests: see tests/sanitize/README.md for the time it takes.
SANITIZE_BUILD ?= build-sanitize
SANITIZE_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
SANITIZE_ASAN := detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=0
SANITIZE_ENV = ASAN_OPTIONS=$(SANITIZE_ASAN) \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitize/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The window tests once more on their own, with Mesa's software driver preloaded: Mesa
# dlclose()s it at XCloseDisplay, and LSan then no longer scans its globals and reports the
# 240 bytes they still point to as a leak it cannot even name ("<unknown module>"); preloaded, it
# stays mapped (tests/sanitize/README.md). verify_asan_link_order=0: it comes before libasan.
SANITIZE_WINDOW_TESTS := ^demo: .*window
MESA_SWRAST := $(firstword $(wildcard /usr/lib/*/dri/swrast_dri.so))
test-sanitize: deps
	@test -f $(SANITIZE_BUILD)/build.ninja || cmake -S . -B $(SANITIZE_BUILD) -G Ninja \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)"
	@ASAN_OPTIONS=detect_leaks=0 cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	@cd $(SANITIZE_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) -E '$(SANITIZE_WINDOW_TESTS)'
	@cd $(SANITIZE_BUILD) && $(SANITIZE_ENV) ASAN_OPTIONS=$(SANITIZE_ASAN):verify_asan_link_order=0 \
	  LD_PRELOAD=$(MESA_SWRAST) ctest --output-on-failure -j $(JOBS) -R '$(SANITIZE_WINDOW_TESTS)'

# libFuzzer targets (tests/fuzz/README.md): clang-15 with -fsanitize=fuzzer,address,undefined
# into build-fuzz; each target runs FUZZ_SECONDS from its seed corpus (tests/fuzz/corpus/ and
# files from tests/data), then its executions and coverage are printed. New inputs go to
# build-fuzz/fuzz-corpus/<target>/, findings to build-fuzz/fuzz-findings/<target>/.
# FUZZ_KEEP_GOING=1: go on after a finding (libFuzzer's fork mode) instead of stopping.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_KEEP_GOING ?= 0
FUZZ_TARGETS ?= fuzz_scene_json fuzz_aff fuzz_ply fuzz_obj_convention fuzz_ms3d fuzz_gltf fuzz_image fuzz_rays
fuzz-build:
	@bash tools/install-deps.sh fuzz
	@test -f $(FUZZ_BUILD)/build.ninja || CC=clang-15 CXX=clang++-15 cmake -S . -B $(FUZZ_BUILD) -G Ninja \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZRAK_FUZZ=ON
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS)
fuzz: fuzz-build
	@FUZZ_KEEP_GOING=$(FUZZ_KEEP_GOING) bash tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)
