//! ex4: the glow, and laser beams between random towers at every level while it glows.

fn main() -> std::process::ExitCode {
    frankenlab::app::run(frankenlab::scenes::show::TowerShow::ex4())
}
