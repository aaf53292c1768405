# grainflow: `make report` replicates the thesis claim by claim; `make test` checks the code.
PROFILE ?= quick
JOBS ?=
OUT ?= .
BIN := target/release/grainflow
JOBS_FLAG := $(if $(JOBS),--jobs $(JOBS),)

.PHONY: report test bless bless-verdicts bench criterion clean

## Build (release), run every stage at $(PROFILE), write figures/, REPORT.md and verdicts/$(PROFILE).ron
## into $(OUT) (default: the checkout; `make report PROFILE=ci OUT=/tmp/ci` is a one-minute preview).
report:
	cargo build --release
	$(BIN) report --profile $(PROFILE) --out $(OUT) $(JOBS_FLAG)

## Unit, integration and snapshot tests (ci profile only).
test:
	cargo test

## Rewrite the snapshots in expected/ and verdicts/ci.ron from the current code (review the diff
## before committing).
bless: bless-verdicts
	rm -f expected/*.snap expected/*.values.ron expected/engine/*.snap
	INSTA_UPDATE=always INSTA_FORCE_PASS=1 cargo test --test stage_snapshots --test engine_trajectories

## Rewrite the committed ci verdicts (verdicts/ci.ron, what `grainflow diff` compares with, and
## verdicts/ci.specs.ron, the trend tests' replayable specs) from a ci report written under
## target/, leaving figures/ and REPORT.md alone.
bless-verdicts:
	cargo build --release
	$(BIN) report --profile ci --quiet --out target/bless-ci
	mkdir -p verdicts
	cp target/bless-ci/verdicts/ci.ron target/bless-ci/verdicts/ci.specs.ron verdicts/

## Engine throughput benchmark: the published comparison systems and the thesis's own.
bench:
	cargo build --release
	$(BIN) bench

## Criterion benchmark of the event loop on small boxes (collisions/s with confidence bounds).
criterion:
	cargo bench --bench engine

## Remove build products, cached results and generated report.
clean:
	rm -rf target results figures REPORT.md
