# The README's two commands:
#   make bench   set up, configure, build, run the default bench scenario
#   make test    set up, configure, build, run the whole suite through CTest
#   make fuzz    build the fuzz targets with clang and run each for 20 s
# Both start from a fresh Debian 12 machine (as root) and install what is
# missing with ci/setup.

.PHONY: all setup configure build test bench sanitize test-sanitize fuzz clean

all: build

setup:
	@ci/setup

configure: setup
	@cmake --preset default >/dev/null

build: configure
	@cmake --build --preset default

test: build
	@ctest --preset default

bench: build
	@build/bin/director bench scenarios/default.yaml --realtime --report build/reports/default; \
	  status=$$?; \
	  echo "make bench: report in build/reports/default/ (index.html, report.json, junit.xml)"; \
	  exit $$status

sanitize:
	@ci/setup
	@cmake --preset sanitize >/dev/null
	@cmake --build --preset sanitize

test-sanitize: sanitize
	@ctest --preset sanitize

# Every libFuzzer target for FUZZ_SECONDS (20) each, two at a time (ci/fuzz).
fuzz:
	@ci/setup
	@ci/fuzz

clean:
	rm -rf build build-sanitize build-fuzz
