//! The `rcsph-post` binary: everything lives in the library ([`rcsph_post::cli`]).

fn main() {
    std::process::exit(rcsph_post::cli::run(std::env::args_os()));
}
