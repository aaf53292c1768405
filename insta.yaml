# insta settings. Snapshots live in expected/ (set in tests/stage_snapshots.rs, which also
# rejects unreferenced snapshots for plain `cargo test`). With CI=true insta never writes or
# accepts snapshots; `make bless` rewrites them deliberately.
behavior:
  force_pass: false
test:
  unreferenced: reject
