//! The command line: the options every program shares (README.md, "The programs"), flattened
//! with clap beside each program's own flags. Unknown flags are errors and `--help`
//! lists both sets.

use std::path::PathBuf;

use clap::{Args, CommandFactory, FromArgMatches, Parser};

/// The largest `--size` side accepted (a readback of 16384 x 16384 is 1 GiB).
pub const MAX_SIDE: u32 = 16384;
pub const MAX_FRAMES: u32 = 1_000_000;
/// Frames the benchmark renders when `--frames` is not given.
pub const BENCHMARK_FRAMES: u32 = 300;

/// A width and height in pixels, each 1 to `MAX_SIDE`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

impl std::str::FromStr for Size {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let parsed = text
            .split_once(['x', 'X'])
            .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
        match parsed {
            Some((width, height))
                if (1..=MAX_SIDE).contains(&width) && (1..=MAX_SIDE).contains(&height) =>
            {
                Ok(Self { width, height })
            }
            _ => Err(format!(
                "expected WIDTHxHEIGHT with both from 1 to {MAX_SIDE}, such as 1280x720"
            )),
        }
    }
}

/// The options of every program.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct Common {
    /// Render offscreen to numbered PNGs in --out (no window needed)
    #[arg(long)]
    pub headless: bool,
    /// Render --frames frames (default 300) at --size with no readback and no window,
    /// and print frame-time statistics
    #[arg(long, conflicts_with = "headless")]
    pub benchmark: bool,
    /// Draw the overlay (the corner panel; H its help) on headless frames too; a
    /// window always draws it
    #[arg(long, conflicts_with = "benchmark")]
    pub ui: bool,
    /// Image or window size in pixels, at most 16384 a side
    #[arg(long, value_name = "WxH", default_value = "1280x720")]
    pub size: Size,
    /// Frames to render [default: 1 headless, 300 benchmark, until Escape in a window]
    #[arg(long, value_name = "N", allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_FRAMES)))]
    pub frames: Option<u32>,
    /// Simulated frames per second of a headless run (the time step is 1/F)
    #[arg(long, value_name = "F", default_value_t = 60.0, allow_negative_numbers = true, value_parser = parse_fps)]
    pub fps: f64,
    /// Simulated time of the first frame, in seconds
    #[arg(long, value_name = "T", default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_at)]
    pub at: f64,
    /// Encode the headless frames into this video with ffmpeg, at --fps
    #[arg(long, value_name = "FILE.mp4", requires = "headless", value_parser = non_empty_path)]
    pub video: Option<PathBuf>,
    /// Where headless PNGs go [default: ./frames] and F12 screenshots [default: .]
    #[arg(long, value_name = "DIR", value_parser = non_empty_path)]
    pub out: Option<PathBuf>,
    /// Random seed; the same seed, time and size give the same image
    #[arg(
        long,
        value_name = "N",
        default_value_t = 0,
        allow_negative_numbers = true
    )]
    pub seed: u64,
    /// Timed key and mouse events, one a line: `T key NAME`, `T down NAME`, `T up NAME`,
    /// `T move X Y`, `T button left|right|middle down|up`, `T wheel DY` (T in seconds
    /// from the start; # comments); the same in both modes
    #[arg(long, value_name = "FILE", value_parser = non_empty_path)]
    pub script: Option<PathBuf>,
}

impl Common {
    pub fn width(&self) -> u32 {
        self.size.width
    }

    pub fn height(&self) -> u32 {
        self.size.height
    }

    /// The folder for headless frames.
    pub fn frames_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from("frames"))
    }

    /// The folder for F12 screenshots.
    pub fn screenshot_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from("."))
    }

    /// Headless options of `width` x `height` for one frame (tests, benchmarks).
    pub fn headless(width: u32, height: u32) -> Self {
        Self {
            headless: true,
            size: Size { width, height },
            frames: Some(1),
            ..Self::default()
        }
    }
}

impl Default for Common {
    fn default() -> Self {
        Self {
            headless: false,
            benchmark: false,
            ui: false,
            size: Size {
                width: 1280,
                height: 720,
            },
            frames: None,
            fps: 60.0,
            at: 0.0,
            out: None,
            video: None,
            seed: 0,
            script: None,
        }
    }
}

/// The range of `--fps`: at the slowest, a million frames span 10^8 s.
pub const FPS_RANGE: (f64, f64) = (0.01, 100_000.0);
/// The latest `--at`: with the frames after it, simulated time stays below about
/// 1.1 x 10^9 s, where an f64 still resolves a tenth of a microsecond.
pub const MAX_AT: f64 = 1.0e9;

fn parse_fps(text: &str) -> Result<f64, String> {
    let (lo, hi) = FPS_RANGE;
    match text.trim().parse::<f64>() {
        Ok(fps) if (lo..=hi).contains(&fps) => Ok(fps),
        _ => Err(format!("expected frames per second from {lo} to {hi}")),
    }
}

fn parse_at(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(at) if (0.0..=MAX_AT).contains(&at) => Ok(at),
        _ => Err(format!("expected a time in seconds from 0 to {MAX_AT}")),
    }
}

fn non_empty_path(text: &str) -> Result<PathBuf, String> {
    if text.is_empty() {
        Err("expected a path, got an empty one".into())
    } else {
        Ok(PathBuf::from(text))
    }
}

const AFTER_HELP: &str = "\
Keys: Escape quit, C camera, O outline, L axes, K light markers, F1/F2/F3 fill/line/point,
F4 60 FPS cap, F12 screenshot, arrows move the camera (Ctrl or Z, Shift or S: other
motions), Alt or X + arrows move the light; see docs/CONTROLS.md.

Environment: FRANKENLAB_VALIDATION=1|0 forces the Vulkan validation layer on or off
(default: on in debug builds); FRANKENLAB_DEVICE=NAME|INDEX picks the Vulkan device;
FRANKENLAB_MSAA=1|2|4 sets the MSAA samples; FRANKENLAB_DETAIL=full|reduced the detail
(reduced: lighting per vertex, coarser tori; default: 4x and full on GPUs, 1x and
reduced on CPU devices such as lavapipe; the choice is printed at start-up).

Exit codes: 0 success, 1 runtime error (no Vulkan, no display, I/O), 2 bad input
(arguments, script files, parameters), 3 the validation layer reported something.";

#[derive(Parser, Debug)]
struct Cli<F: Args> {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    program: F,
}

/// Parses `args` (without the program name) into the common options and the
/// program's flags `F`. Errors, `--help` and `--version` come as clap errors, to be
/// printed with `clap::Error::print` and exit with `clap::Error::exit_code`.
pub fn parse<F: Args + FromArgMatches>(
    name: &'static str,
    about: &'static str,
    args: impl IntoIterator<Item = String>,
) -> Result<(Common, F), clap::Error> {
    let mut command = Cli::<F>::command()
        .name(name)
        .about(about)
        .after_help(AFTER_HELP);
    let matches =
        command.try_get_matches_from_mut(std::iter::once(name.to_string()).chain(args))?;
    let cli = Cli::<F>::from_arg_matches(&matches).map_err(|e| e.format(&mut command))?;
    Ok((cli.common, cli.program))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shell::program::NoFlags;

    fn run(args: &[&str]) -> Result<Common, clap::Error> {
        parse::<NoFlags>("ex1", "test", args.iter().map(|s| s.to_string())).map(|(c, _)| c)
    }

    #[test]
    fn defaults() {
        assert_eq!(run(&[]).unwrap(), Common::default());
    }

    #[test]
    fn every_flag() {
        let o = run(&[
            "--headless",
            "--size",
            "640x480",
            "--frames",
            "5",
            "--fps",
            "24",
            "--at=2.5",
            "--out",
            "x",
            "--seed",
            "7",
            "--script",
            "s.txt",
        ])
        .unwrap();
        assert!(o.headless);
        assert_eq!((o.width(), o.height(), o.frames), (640, 480, Some(5)));
        assert_eq!((o.fps, o.at, o.seed), (24.0, 2.5, 7));
        assert_eq!(o.out, Some(PathBuf::from("x")));
        assert_eq!(o.script, Some(PathBuf::from("s.txt")));
        assert!(run(&["--benchmark"]).unwrap().benchmark);
    }

    #[test]
    fn bad_input_is_an_error() {
        for args in [
            &["--size", "0x0"][..],
            &["--size", "banana"],
            &["--size", "100x"],
            &["--size", "20000x10"],
            &["--frames", "-3"],
            &["--frames", "0"],
            &["--fps", "0"],
            &["--fps", "NaN"],
            &["--at", "-1"],
            &["--at", "inf"],
            &["--at", "1e16"],
            &["--fps", "1e-8"],
            &["--fps", "1e6"],
            &["--seed", "-1"],
            &["--out", ""],
            &["--script"],
            &["--frames"],
            &["--bogus"],
            &["--headless=yes"],
            &["--headless", "--benchmark"],
        ] {
            assert!(run(args).is_err(), "{args:?} was accepted");
        }
    }

    #[test]
    fn messages_name_the_flag_and_value() {
        let e = run(&["--frames", "-3"]).unwrap_err().to_string();
        assert!(e.contains("--frames") && e.contains("-3"), "{e}");
        let e = run(&["--what"]).unwrap_err().to_string();
        assert!(e.contains("--what"), "{e}");
        assert_eq!(run(&["--what"]).unwrap_err().exit_code(), 2);
    }

    #[test]
    fn help_lists_the_common_flags_and_keys() {
        let e = run(&["--help"]).unwrap_err();
        assert_eq!(e.kind(), clap::error::ErrorKind::DisplayHelp);
        assert_eq!(e.exit_code(), 0);
        let text = e.to_string();
        assert!(
            text.contains("--headless") && text.contains("--benchmark"),
            "{text}"
        );
        assert!(text.contains("F12 screenshot"), "{text}");
    }
}
