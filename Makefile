# Manikin: the two commands of the README, and a few more for developers.
#   make demo   install missing Debian packages, build Release, run the main job
#   make test   install missing Debian packages, check the formatting, build, run the whole
#               suite (incl. sanitizers)
#   make format-check  clang-format over the tracked C++ files, changing nothing
#   make lint   clang-tidy (.clang-tidy) over the library and tool sources
#   make bench  run the Google Benchmark programs
#   make bench-peers  Manikin against MuJoCo on e_ped50el (docs/performance.md)
#   make docs   regenerate docs/deck-reference.md and models/joint_types.json from the tables

JOBS  ?= 2

# ccache hashes the compiler's command line: with paths taken relative to the checkout (and
# the working directory left out of the debug builds' hash), a fresh clone in another folder
# (CI) reuses what an earlier build compiled.
export CCACHE_BASEDIR := $(CURDIR)
export CCACHE_NOHASHDIR := 1
BUILD ?= build/release
ASAN  ?= build/asan

.PHONY: all deps build demo test test-fast test-sanitize format-check lint bench bench-peers bench-count docs family settle clean

all: build

deps:
	@tools/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD) -j$(JOBS)

demo: build
	@tools/demo.sh $(BUILD)

# The formatting is checked first (a second), so that a badly formatted change fails before the
# build. Prerequisites run left to right (no -j on make itself; JOBS goes to cmake and ctest).
test: format-check test-fast test-sanitize

test-fast: build
	@ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# The reader, the checker, the bad-deck corpus, the solver and the tools under AddressSanitizer and
# UndefinedBehaviorSanitizer.
test-sanitize: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DMANIKIN_SANITIZE=ON -DMANIKIN_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(ASAN) -j$(JOBS) --target manikin_core_tests manikin_sim_tests manikin_scale_tests manikin_injury_tests manikin_render_tests manikin-check manikin-sim manikin-injury manikin-jntpos manikin-scale
	@ctest --test-dir $(ASAN) -L sanitize --output-on-failure -j$(JOBS)

# The tracked C++ sources against .clang-format (STYLE.md §9); names every file that differs.
format-check: deps
	@git ls-files -z '*.cc' '*.h' | xargs -0 clang-format --dry-run -Werror
	@echo "format-check: $$(git ls-files '*.cc' '*.h' | wc -l) files formatted"

# clang-tidy (.clang-tidy: the checks and why some are off) over the sources of the libraries and
# tools, tests excluded, with the compile commands of $(BUILD); any finding fails. Slow: minutes.
# -Wno-unknown-warning-option: clang does not know some of GCC's -Wno-* options in the commands.
LINT_DIRS := libcore sim scale injury render tools
lint: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@git ls-files -z $(foreach d,$(LINT_DIRS),'$(d)/*.cc') | \
	  xargs -0 -n 4 -P $(JOBS) clang-tidy -p $(BUILD) --quiet --warnings-as-errors='*' \
	    --extra-arg=-Wno-unknown-warning-option
	@echo "lint: clean"

bench: build
	@for b in $(BUILD)/bench/manikin_bench_*; do echo "== $$b"; $$b; done

# Manikin against MuJoCo 2.2.2 on the car-pedestrian impact, interleaved, minimum of 3 rounds;
# installs the peer's Debian packages if missing. PEERS: the peer's folder (to_mjcf.py,
# mjbench.c), not part of this repository.
PEERS ?= ../shared/bench/peers/ped50el
bench-peers: build
	@tools/bench-peers.sh $(BUILD) $(PEERS) 3

# The instructions of a 20 ms pedestrian run, whole and per phase of the step, counted by
# callgrind in a build without -march=native (build/count): a load-independent figure for
# comparing two versions (installs valgrind if missing).
bench-count: deps
	@tools/count-instructions.sh build/count 0.02 models/e_ped50el.xml

docs: build
	@$(BUILD)/tools/manikin-deckref docs/deck-reference.md
	@$(BUILD)/tools/manikin-deckref --joint-types models/joint_types.json
	@echo "docs/deck-reference.md and models/joint_types.json regenerated"

# The pedestrian settling workflow: settle on the ground, import the joint positions with
# manikin-jntpos, run the impact from the settled posture (into build/demo/).
settle: build
	@tools/settle.sh $(BUILD) build/demo

# Regenerates the scaled pedestrians (models/h_ped3yel, h_ped6yel, h_ped05el, h_ped95el) from
# models/h_ped50el.par; the ctest model.pedestrian_family fails when they are out of date.
family: build
	@models/pedestrian_family/make_family.sh $(BUILD)/tools/manikin-scale models
	@for m in h_ped3yel h_ped6yel h_ped05el h_ped95el; do \
	  mv models/$$m.scale.txt models/$$m.scale.csv models/pedestrian_family/; rm -f models/$${m}_e_ped50el.xml; done
	@echo "models/h_ped{3yel,6yel,05el,95el}_{usr,inc}.xml and their reports in models/pedestrian_family/ regenerated"

clean:
	rm -rf build
