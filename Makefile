# libsph - build, test, benchmark, validate.
#
#   make                 ./sph, build/libsph.a, build/libsph.so
#   make test            C tests (cmocka) and Python tests (pytest)
#   make asan            the C tests under address and UB sanitizers
#   make test-clang      the C tests built by clang (installs it if missing)
#   make fuzz            libFuzzer on the scene reader or, FUZZ_TARGET=
#                        checkpoint, the checkpoint reader (clang)
#   make bench           benchmark table (build/bench.csv)
#   make bench-splishsplash  the same cases against SPlisHSPlasH
#   make validate        validation against experiment and theory
#   make validate-pysph  case 1's dam break run by PySPH beside libsph
#   make install         sph, sph.h, libsph.a/.so and libsph.pc under PREFIX
#   make OPENMP=0        serial library
#   make CC=clang        any C99 compiler with OpenMP

CC      ?= cc
OPENMP  ?= 1
PYTHON  ?= python3
BUILD   ?= build
SPH_BIN ?= sph

WARN    := -std=c99 -Wall -Wextra -pedantic -Werror -Wshadow \
           -Wmissing-prototypes -Wstrict-prototypes -Wpointer-arith \
           -Wcast-qual -Wundef -Wvla -Wformat=2 -Wwrite-strings \
           -Wold-style-definition -Wredundant-decls -Wnested-externs
OPT     ?= -O3
CFLAGS  ?=
# math errno and FP traps are never used; without them the pair loops
# vectorise (sqrt, and the branch-free kernel max(2-q, 0))
BASE    := $(WARN) $(OPT) -fno-math-errno -fno-trapping-math -fPIC -fvisibility=hidden \
           -Iinclude -Icsrc
ifeq ($(OPENMP),1)
OMPFLAG := -fopenmp
else
OMPFLAG := -fopenmp-simd
endif
ALLFLAGS = $(BASE) $(OMPFLAG) $(CFLAGS)
LDLIBS  := -lm

LIB_SRC := $(wildcard csrc/*.c)
CLI_SRC := $(wildcard csrc/cli/*.c)
LIB_OBJ := $(LIB_SRC:csrc/%.c=$(BUILD)/obj/%.o)
CLI_OBJ := $(CLI_SRC:csrc/cli/%.c=$(BUILD)/obj/cli/%.o)
HEADERS := include/sph.h $(wildcard csrc/*.h) $(wildcard csrc/cli/*.h)

TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

.PHONY: test-clang install fuzz bench-bridge bench-splishsplash validate-pysph scene-docs all test test-c test-python test-ros asan bench validate clean cmocka venv

all: $(SPH_BIN) $(BUILD)/libsph.a $(BUILD)/libsph.so

$(BUILD)/obj/%.o: csrc/%.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(CC) $(ALLFLAGS) -c $< -o $@

$(BUILD)/libsph.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

# The shared library names its ABI's major version (libsph.so.1): a program
# linked against it needs no rebuild while the major version stands.
VERSION := $(shell sed -n 's/^\#define SPH_VERSION_STRING "\(.*\)"/\1/p' include/sph.h)
SONAME  := libsph.so.$(firstword $(subst ., ,$(VERSION)))

$(BUILD)/libsph.so: $(LIB_OBJ)
	$(CC) $(ALLFLAGS) -shared -Wl,-soname,$(SONAME) -o $@ $^ $(LDLIBS)

$(SPH_BIN): $(CLI_OBJ) $(BUILD)/libsph.a
	$(CC) $(ALLFLAGS) -o $@ $(CLI_OBJ) $(BUILD)/libsph.a $(LDLIBS)

# ---- install -------------------------------------------------------------

PREFIX  ?= /usr/local
DESTDIR ?=
LIBDIR  := $(DESTDIR)$(PREFIX)/lib
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/include \
	    $(LIBDIR)/pkgconfig
	install -m 755 $(SPH_BIN) $(DESTDIR)$(PREFIX)/bin/sph
	install -m 644 include/sph.h $(DESTDIR)$(PREFIX)/include/sph.h
	install -m 644 $(BUILD)/libsph.a $(LIBDIR)/libsph.a
	install -m 755 $(BUILD)/libsph.so $(LIBDIR)/libsph.so.$(VERSION)
	ln -sf libsph.so.$(VERSION) $(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(LIBDIR)/libsph.so
	printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$${prefix}/lib' \
	    'includedir=$${prefix}/include' '' 'Name: libsph' \
	    'Description: Smoothed Particle Hydrodynamics for liquids (C99, OpenMP)' \
	    'Version: $(VERSION)' 'Cflags: -I$${includedir}' \
	    'Libs: -L$${libdir} -lsph' 'Libs.private: $(OMPFLAG) $(LDLIBS)' \
	    > $(LIBDIR)/pkgconfig/libsph.pc

# ---- benchmark -----------------------------------------------------------

$(BUILD)/bench: csrc/bench/bench.c csrc/cli/atomic_file.c csrc/cli/atomic_file.h \
		$(BUILD)/libsph.a include/sph.h
	$(CC) $(ALLFLAGS) -o $@ csrc/bench/bench.c csrc/cli/atomic_file.c \
	    $(BUILD)/libsph.a $(LDLIBS)

bench: $(BUILD)/bench
	./$(BUILD)/bench --csv $(BUILD)/bench.csv $(BENCH_ARGS)

# ---- tests -----------------------------------------------------------------

CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)

cmocka:
	@sh tests/ensure_cmocka.sh

$(BUILD)/tests/%: tests/%.c tests/test_util.h $(BUILD)/libsph.a $(HEADERS)
	@mkdir -p $(dir $@)
	$(CC) $(ALLFLAGS) $(CMOCKA_CFLAGS) -Itests -o $@ $< $(BUILD)/libsph.a \
	    $(CMOCKA_LIBS) $(LDLIBS)

test-c: cmocka all
	@$(MAKE) --no-print-directory $(TEST_BIN)
	@set -e; for t in $(TEST_BIN); do echo "== $$t"; ./$$t; done

test: test-c test-python

# Python tests in a local virtual environment with pinned packages.
VENV := $(BUILD)/venv
REQUIREMENTS := bridge/requirements.txt bridge/requirements-tools.txt \
                bridge/requirements-dds.txt bridge/requirements-test.txt
$(VENV)/.stamp: $(REQUIREMENTS) tests/ensure_venv.sh
	@sh tests/ensure_venv.sh $(PYTHON) $(VENV) $(REQUIREMENTS)
	@touch $@

venv: $(VENV)/.stamp

test-python: all $(BUILD)/bench $(VENV)/.stamp test-ros
	SPH_LIBRARY=$(CURDIR)/$(BUILD)/libsph.so SPH_BENCH=$(CURDIR)/$(BUILD)/bench \
	    $(VENV)/bin/python -m pytest -q bridge/tests tests/validation \
	    tests/test_readme.py tests/test_install.py tests/test_bench_args.py \
	    --ignore=bridge/tests/test_node.py

# The rclpy node on ROS 2 Jazzy's own rclpy and Fast DDS (the ros-jazzy-*
# wheels), in an environment of its own: those wheels re-start every
# Python of their environment once to set LD_LIBRARY_PATH.
ROS_VENV := $(BUILD)/venv-ros
ROS_REQUIREMENTS := bridge/requirements.txt bridge/requirements-dds.txt \
                    bridge/requirements-test.txt bridge/requirements-ros.txt
$(ROS_VENV)/.stamp: $(ROS_REQUIREMENTS) tests/ensure_venv.sh
	@sh tests/ensure_venv.sh $(PYTHON) $(ROS_VENV) $(ROS_REQUIREMENTS)
	@touch $@

test-ros: all $(ROS_VENV)/.stamp
	SPH_LIBRARY=$(CURDIR)/$(BUILD)/libsph.so $(ROS_VENV)/bin/python -m pytest \
	    -q bridge/tests/test_node.py

# Validation against experiment and theory (QUICK=1: the CI form;
# EXTRAS=1: also the runs that give only extra lines).
validate: all $(VENV)/.stamp
	SPH_LIBRARY=$(CURDIR)/$(BUILD)/libsph.so $(VENV)/bin/python -u \
	    tests/validation/validate.py $(if $(QUICK),--quick) \
	    $(if $(EXTRAS),--extras) $(VALIDATE_ARGS)

# The ROS bridge's figures: cloud build, serialisation (rosbags, Cyclone
# DDS, ROS 2's rclpy), record rate; in the ROS environment, for rclpy.
bench-bridge: all $(ROS_VENV)/.stamp
	SPH_LIBRARY=$(CURDIR)/$(BUILD)/libsph.so $(ROS_VENV)/bin/python -m \
	    sph_bridge.bench --csv $(BUILD)/bench_bridge.csv

# libsph's speed against SPlisHSPlasH's wheel, same cases, one run
# (tests/bench/splishsplash.py; its own environment: the wheel is large).
SPLASH_VENV := $(BUILD)/venv-splash
$(SPLASH_VENV)/.stamp: tests/bench/requirements-splishsplash.txt tests/ensure_venv.sh
	@sh tests/ensure_venv.sh $(PYTHON) $(SPLASH_VENV) $<
	@touch $@

bench-splishsplash: $(BUILD)/bench $(SPLASH_VENV)/.stamp
	$(SPLASH_VENV)/bin/python tests/bench/splishsplash.py \
	    --bench $(BUILD)/bench $(SPLASH_ARGS)

# Case 1's dam break run by PySPH beside libsph, same front and figures
# (tests/validation/pysph_dam_break.py; PySPH in an environment of its own,
# built from its source package against the pinned build requirements).
PYSPH_VENV := $(BUILD)/venv-pysph
$(PYSPH_VENV)/.stamp: tests/validation/requirements-pysph.txt tests/ensure_venv.sh
	@sh tests/ensure_venv.sh $(PYTHON) $(PYSPH_VENV) $<
	$(PYSPH_VENV)/bin/python -m pip install -q --disable-pip-version-check \
	    --no-build-isolation pysph==1.0b2
	@touch $@

validate-pysph: all $(VENV)/.stamp $(PYSPH_VENV)/.stamp
	SPH_LIBRARY=$(CURDIR)/$(BUILD)/libsph.so $(VENV)/bin/python -u \
	    tests/validation/pysph_dam_break.py \
	    --pysph-python $(CURDIR)/$(PYSPH_VENV)/bin/python $(PYSPH_ARGS)

# The C tests of a build in its own directory build/$(1), made with the
# make variables $(2): same sources and tests, its own sph for test_cli.
define variant_tests
	@$(MAKE) --no-print-directory BUILD=build/$(1) SPH_BIN=build/$(1)/sph \
	    $(2) all $(TEST_SRC:tests/%.c=build/$(1)/tests/%)
	@set -e; for t in $(TEST_SRC:tests/%.c=build/$(1)/tests/%); do \
	    echo "== $$t ($(1))"; SPH_CLI=./build/$(1)/sph ./$$t; done
endef

# Sanitizer build.
ASAN := OPT="-O1 -g" \
        CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
asan: cmocka
	$(call variant_tests,asan,$(ASAN))

# The README's `make CC=clang` (warnings are errors here too), installing
# Debian's clang and libomp-dev when missing (tests/ensure_clang.sh).
test-clang: cmocka
	@sh tests/ensure_clang.sh
	$(call variant_tests,clang,CC=clang)

# Coverage-guided fuzzing with clang's libFuzzer under the address and UB
# sanitizers, for FUZZ_SECONDS: FUZZ_TARGET=scene (tests/fuzz/fuzz_scene.c,
# the scene reader and world builder; its corpus starts from the scenes)
# or checkpoint (fuzz_checkpoint.c, sph_world_restore; from a checkpoint
# the CLI writes). The corpus grows in build/fuzz/TARGET/, a crashing
# input is left in build/fuzz/. FUZZ_RUNS=N stops after N inputs instead
# and FUZZ_SEED=S fixes libFuzzer's random seed: CI's short pass, which
# differs between runs only where libFuzzer's choices follow its timing.
FUZZ_SECONDS ?= 600
FUZZ_TARGET ?= scene
FUZZ_SEED ?= 0
FUZZ := $(BUILD)/fuzz
FUZZ_CORPUS := $(FUZZ)/$(FUZZ_TARGET)
FUZZ_LIMIT = $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS),-max_total_time=$(FUZZ_SECONDS)) \
    -seed=$(FUZZ_SEED) -timeout=60
fuzz: $(SPH_BIN)
	@mkdir -p $(FUZZ_CORPUS)
	clang $(WARN) -Wno-pass-failed -g -O1 -fopenmp -Iinclude -Icsrc \
	    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	    -o $(FUZZ)/fuzz_$(FUZZ_TARGET) tests/fuzz/fuzz_$(FUZZ_TARGET).c \
	    $(LIB_SRC) $(LDLIBS)
ifeq ($(FUZZ_TARGET),checkpoint)
	./$(SPH_BIN) scenes/single_particle_2d.ini --steps 3 --quiet \
	    --out $(FUZZ)/run --checkpoint $(FUZZ_CORPUS)/seed.bin
	$(FUZZ)/fuzz_checkpoint $(FUZZ_LIMIT) -artifact_prefix=$(FUZZ)/ $(FUZZ_CORPUS)
else
	cp scenes/*.ini tests/validation/scenes/*.ini $(FUZZ_CORPUS)/
	printf '%s\n%%%%\n%s\n' "$$(cat scenes/hydrostatic_2d.ini)" \
	    'fluid_block[0].max=0.1 0.05' > $(FUZZ_CORPUS)/overrides.ini
	./$(SPH_BIN) --keys | awk -F'`' 'NF > 2 { split($$2, k, "."); \
	    print "\"" k[2] "\""; print "\"[" k[1] "]\""; print "\"" $$2 "=\"" }' \
	    | sort -u > $(FUZZ)/keys.dict
	$(FUZZ)/fuzz_scene -dict=$(FUZZ)/keys.dict $(FUZZ_LIMIT) -max_len=4096 \
	    -artifact_prefix=$(FUZZ)/ $(FUZZ_CORPUS)
endif

# Regenerates the key table in scenes/README.md from ./sph --keys.
scene-docs: $(SPH_BIN)
	@awk -v keys="$$(./$(SPH_BIN) --keys)" \
	    '/<!-- keys: generated/ {print; print keys; skip=1; next} \
	     /<!-- keys:end -->/ {skip=0} !skip' scenes/README.md > scenes/README.md.tmp
	@mv scenes/README.md.tmp scenes/README.md

clean:
	rm -rf $(BUILD) sph
