# One-command set-up: `make run` (the main job) and `make test` (the test suite).
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test test-cluster lint bench bench-cluster configs clean wheel-check screenshots \
	reproduce reproduce-walk reproduce-approach walk-gif baseline

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

## run: create the environment and run `biped learn --joint hip --strides 200`
run: $(STAMP)
	$(BIN)/biped learn --joint hip --strides 200

## test: create/update the environment with test extras and run the test suite, on
## TEST_JOBS processes (pytest-xdist; CI's machine has 2 cores), a test file to a process so
## each module-scoped fixture is built once; TEST_JOBS=0 runs it in this process. The Ray
## cluster tests are test-cluster's (they need its extra; with it installed they would run twice)
TEST_JOBS ?= 2
test: $(STAMP)
	$(BIN)/ruff check biped_cli tests benchmarks urdf docs
	$(BIN)/python -m pytest -n $(TEST_JOBS) --dist loadfile -m 'not cluster'

## test-cluster: add the cluster extra (Ray) and run the two-node Ray cluster test (root, unshare)
test-cluster: $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[test,cluster]'
	$(BIN)/python -m pytest -m cluster

lint: $(STAMP)
	$(BIN)/ruff check biped_cli tests benchmarks urdf docs

## bench: print the speed figures quoted in the README
bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py

## screenshots: regenerate docs/screenshots/ (needs libreoffice, pdftoppm and chromium)
screenshots: $(STAMP)
	$(BIN)/python docs/screenshots.py docs/screenshots

## bench-cluster: the sweep's wall time with loky and with a 2-node Ray cluster on this machine
bench-cluster: $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[test,cluster]'
	$(BIN)/python benchmarks/bench_cluster.py

## configs: regenerate configs/thesis.yaml from the embedded defaults
configs: $(STAMP)
	$(BIN)/biped config > configs/thesis.yaml

## reproduce: run the thesis's experiment grid and the forgetting study, then the report
reproduce: $(STAMP)
	$(BIN)/biped reproduce

## reproduce-walk: the chapter-8 walk study (20 ball positions x tables/gait), then the report
reproduce-walk: $(STAMP)
	$(BIN)/biped reproduce --study walk

## reproduce-approach: the learned approach against the hand rule (20 held-out balls x 5 seeds,
## 60 learning episodes each; hours on 2 cores), then the report with its approach section
reproduce-approach: $(STAMP)
	$(BIN)/biped reproduce --study approach --seeds 5 --results results/approach

## walk-gif: regenerate docs/walk.gif (a walk to the ball at 1.5 m and the kick)
walk-gif: $(STAMP)
	rm -rf build/walk-gif
	$(BIN)/biped walk --robot thesis10 --ball 1.5 0 --kick --results build/walk-gif -q
	cp build/walk-gif/walk-tables-sagittal-*/walk.gif docs/walk.gif

## baseline: regenerate the CI regression baseline (tests/baseline.json) on purpose
baseline: $(STAMP)
	$(BIN)/python -m biped_cli.studies.regression tests/baseline.json

clean:
	rm -rf $(VENV) build *.egg-info

## wheel-check: build the wheel, install it with its dependencies in a fresh venv, run it elsewhere
wheel-check: $(STAMP)
	rm -rf build/wheel-check && mkdir -p build/wheel-check/elsewhere
	$(BIN)/python -m pip wheel --quiet --no-deps -w build/wheel-check .
	$(PYTHON) -m venv build/wheel-check/venv
	build/wheel-check/venv/bin/python -m pip install --quiet build/wheel-check/biped-*.whl
	cd build/wheel-check/elsewhere && ../venv/bin/biped learn --joint hip --strides 3 \
		--results results && ../venv/bin/biped detect --ball 1.5 0 --results results
