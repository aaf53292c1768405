# grainflow: `make report` replicates the thesis claim by claim; `make test` checks the code.
PROFILE ?= quick
JOBS ?=
BIN := target/release/grainflow
JOBS_FLAG := $(if $(JOBS),--jobs $(JOBS),)

.PHONY: report test bless bench criterion clean

## Build (release), run every stage at $(PROFILE), write figures/ and REPORT.md.
report:
	cargo build --release
	$(BIN) report --profile $(PROFILE) $(JOBS_FLAG)

## Unit, integration and snapshot tests (ci profile only).
test:
	cargo test

## Rewrite the snapshots in expected/ from the current code (review the diff before committing).
bless:
	rm -f expected/*.snap expected/*.values.ron expected/engine/*.snap
	INSTA_UPDATE=always INSTA_FORCE_PASS=1 cargo test --test stage_snapshots --test engine_trajectories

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
