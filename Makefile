# mfrod front door. CMake does the building; this file names the user's commands.
#   make        build the library and build/mfrod
#   make run    install what is missing, build, solve examples/catenary.yaml into results/
#   make test   install what is missing, build, run the whole suite (plain and ASan+UBSan builds)
JOBS    ?= 2
WERROR  ?= $(or $(MFROD_WERROR),OFF)
CMAKE_FLAGS ?=

.PHONY: all deps build run test test-plain test-sanitize bench study valgrind clean format fuzz

all: build

deps:
	@./scripts/install-deps.sh

build: deps
	@cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMFROD_WERROR=$(WERROR) $(CMAKE_FLAGS) >/dev/null
	@cmake --build build -j $(JOBS)

build-sanitize: deps
	@cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DMFROD_SANITIZE=ON -DMFROD_WERROR=$(WERROR) >/dev/null
	@cmake --build build-sanitize -j $(JOBS)

run: build
	@mkdir -p results
	./build/mfrod solve examples/catenary.yaml -o results
	@./build/mfrod plot results/result.json -o results >/dev/null && echo "plot: results/catenary.png" || true

test-plain: build
	@cd build && ctest --output-on-failure -j $(JOBS)

test-sanitize: build-sanitize
	@cd build-sanitize && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) -LE slow

test: test-plain test-sanitize

# make install [PREFIX=/usr/local] [DESTDIR=]: the header, libmfrod.so and libmfrod.a, the program,
# lib/pkgconfig/mfrod.pc and lib/cmake/mfrod/ (both relocatable: they find the prefix themselves).
PREFIX ?= /usr/local
.PHONY: install
install: build
	@DESTDIR="$(DESTDIR)" cmake --install build --prefix "$(PREFIX)"

bench: build
	@./bench/run.sh

# The C tests under valgrind's memcheck (slow: not part of `make test`; ASan covers it there).
valgrind: build
	@cd build && for t in test_*; do [ -x "$$t" ] || continue; \
	  valgrind -q --error-exitcode=9 --leak-check=full ./$$t >/dev/null 2>$$t.valgrind \
	  && echo "valgrind clean: $$t" || { echo "valgrind: $$t (see build/$$t.valgrind)"; exit 1; }; done

# The measured studies behind the defaults and the comparison of the methods (docs/).
study: build
	@bash bench/study_defaults.sh
	@bash bench/study_methods.sh

# libFuzzer campaign (docs/reliability.md): FUZZ_SECONDS per target; non-zero when a target crashed.
fuzz:
	@FUZZ_SECONDS=$(or $(FUZZ_SECONDS),60) ./scripts/fuzz.sh all

format:
	@clang-format -i $$(git ls-files '*.c' '*.h')

clean:
	rm -rf build build-sanitize
