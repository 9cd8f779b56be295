PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: venv browser test docs demo demo-kernel bench lint clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,ray,rl,docs]'
	touch $(STAMP)

venv: $(STAMP)

# The replay viewer's tests run in Debian's headless chromium through chromedriver
# (installed here when missing; nothing downloads a browser of its own).
browser:
	@command -v chromium >/dev/null && command -v chromedriver >/dev/null || { \
	  echo "installing chromium and chromium-driver (Debian) for the viewer's browser tests"; \
	  DEBIAN_FRONTEND=noninteractive apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium chromium-driver; }

test: $(STAMP) browser
	$(BIN)/ruff check mpades domains coach experiments tests examples
	$(MAKE) --no-print-directory docs
	$(BIN)/python -m pytest

# The API reference from the docstrings (Sphinx autodoc): any warning fails the build.
docs: $(STAMP)
	$(BIN)/sphinx-build -E -W --keep-going -q -b html docs/api build/docs
	@echo "API reference: build/docs/index.html"

# The main job: study S1 (coaching a predator with limitations), quick variant,
# end to end: 81 seeded runs on a local pool, then the report with its claim table.
demo: $(STAMP)
	rm -f runs/demo/limitations.sqlite
	$(BIN)/mpades experiment run limitations --quick --db runs/demo/limitations.sqlite
	$(BIN)/mpades experiment report limitations --quick --db runs/demo/limitations.sqlite --out runs/demo/report
	@echo "report and plots: runs/demo/report/ (report.md, *.png)"

# The kernel on its own: the benchmark world and its think-time table.
demo-kernel: $(STAMP)
	$(BIN)/mpades run examples/bench.toml --out runs/demo-kernel --trace
	$(BIN)/mpades profile runs/demo-kernel

bench: $(STAMP)
	$(BIN)/python -m pytest tests/benchmarks --benchmark-only --benchmark-enable -p no:randomly

lint: $(STAMP)
	$(BIN)/ruff check mpades domains coach experiments tests examples

clean:
	rm -rf $(VENV) runs .pytest_cache
