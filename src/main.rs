//! The `grainflow` command; see `grainflow --help`.

/// Large engine arrays on huge pages (see `engine::hugepages`).
#[global_allocator]
static ALLOC: grainflow::engine::hugepages::HugePages = grainflow::engine::hugepages::HugePages;

fn main() -> std::process::ExitCode {
    grainflow::cli::main()
}
