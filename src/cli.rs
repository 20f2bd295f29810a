//! Command-line options shared by every program (SPEC section 6).

use std::path::PathBuf;

/// The largest `--size` side accepted (a readback of 16384 x 16384 is 1 GiB).
pub const MAX_SIDE: u32 = 16384;
pub const MAX_FRAMES: u32 = 1_000_000;

#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub headless: bool,
    pub width: u32,
    pub height: u32,
    /// Frames to render: headless default 1; windowed default unlimited.
    pub frames: Option<u32>,
    /// Simulated frames per second of a headless run (the time step is 1 / fps).
    pub fps: f64,
    /// Simulated time of the first frame, in seconds.
    pub at: f64,
    /// Where headless frames go (default `frames`) and where screenshots go (default:
    /// the current directory).
    pub out: Option<PathBuf>,
    pub seed: u64,
    /// Timed input events (`input::script`).
    pub script: Option<PathBuf>,
}

impl Options {
    /// The folder for headless frames.
    pub fn frames_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from("frames"))
    }

    /// The folder for F12 screenshots.
    pub fn screenshot_dir(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from("."))
    }
}

impl Default for Options {
    fn default() -> Self {
        Self {
            headless: false,
            width: 1280,
            height: 720,
            frames: None,
            fps: 60.0,
            at: 0.0,
            out: None,
            seed: 0,
            script: None,
        }
    }
}

/// What the command line asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    Run(Options),
    Help,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CliError {
    #[error("unknown argument {0:?}")]
    Unknown(String),
    #[error("{0} needs a value")]
    MissingValue(&'static str),
    #[error("{flag} expects {expected}, got {got:?}")]
    BadValue {
        flag: &'static str,
        expected: &'static str,
        got: String,
    },
}

pub fn usage(program: &str) -> String {
    format!(
        "usage: {program} [--headless] [--size WxH] [--frames N] [--fps F] [--at T] [--out DIR] [--seed N] [--script FILE]

  --headless    render offscreen to numbered PNGs in --out (no window needed)
  --size WxH    image or window size in pixels (default 1280x720, at most {MAX_SIDE} a side)
  --frames N    frames to render (headless default 1; windowed default: until Escape)
  --fps F       simulated frames per second of a headless run (default 60)
  --at T        simulated time of the first frame in seconds (default 0)
  --out DIR     where headless PNGs go (default ./frames) and F12 screenshots (default .)
  --seed N      random seed (default 0); the same seed, time and size give the same image
  --script FILE timed key and mouse events, one a line: `T key NAME`, `T down NAME`,
                `T up NAME`, `T move X Y`, `T button left|right|middle down|up`, `T wheel DY`
                (T in seconds from the start; # comments); the same in both modes

keys: Escape quit, C camera, O outline, L axes, K light markers, F1/F2/F3 fill/line/point,
F4 60 FPS cap, F12 screenshot, arrows move the camera (Ctrl or Z, Shift or S: other
motions), Alt or X + arrows move the light; see docs/CONTROLS.md

environment: FRANKENLAB_VALIDATION=1|0 forces the Vulkan validation layer on or off
(default: on in debug builds); FRANKENLAB_DEVICE=NAME|INDEX picks the Vulkan device."
    )
}

pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Command, CliError> {
    let mut options = Options::default();
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        let mut value = |name: &'static str| {
            inline
                .clone()
                .or_else(|| args.next())
                .ok_or(CliError::MissingValue(name))
        };
        match flag.as_str() {
            "-h" | "--help" => return Ok(Command::Help),
            "--headless" if inline.is_none() => options.headless = true,
            "--size" => (options.width, options.height) = parse_size(&value("--size")?)?,
            "--frames" => {
                let n = parse_number::<u32>(
                    "--frames",
                    "a whole number of frames from 1",
                    &value("--frames")?,
                )?;
                if !(1..=MAX_FRAMES).contains(&n) {
                    return Err(bad(
                        "--frames",
                        "a whole number of frames from 1 to 1000000",
                        n.to_string(),
                    ));
                }
                options.frames = Some(n);
            }
            "--fps" => {
                let text = value("--fps")?;
                let fps = parse_number::<f64>("--fps", "a positive number", &text)?;
                if !(fps.is_finite() && fps > 0.0 && fps <= 100_000.0) {
                    return Err(bad("--fps", "a positive number up to 100000", text));
                }
                options.fps = fps;
            }
            "--at" => {
                let text = value("--at")?;
                let at = parse_number::<f64>("--at", "a time in seconds, 0 or more", &text)?;
                if !(at.is_finite() && at >= 0.0) {
                    return Err(bad("--at", "a time in seconds, 0 or more", text));
                }
                options.at = at;
            }
            "--out" => {
                let dir = value("--out")?;
                if dir.is_empty() {
                    return Err(bad("--out", "a directory", dir));
                }
                options.out = Some(PathBuf::from(dir));
            }
            "--script" => {
                let file = value("--script")?;
                if file.is_empty() {
                    return Err(bad("--script", "a file", file));
                }
                options.script = Some(PathBuf::from(file));
            }
            "--seed" => {
                options.seed = parse_number("--seed", "a whole number from 0", &value("--seed")?)?
            }
            _ => return Err(CliError::Unknown(arg)),
        }
    }
    Ok(Command::Run(options))
}

fn bad(flag: &'static str, expected: &'static str, got: String) -> CliError {
    CliError::BadValue {
        flag,
        expected,
        got,
    }
}

fn parse_number<T: std::str::FromStr>(
    flag: &'static str,
    expected: &'static str,
    text: &str,
) -> Result<T, CliError> {
    text.trim()
        .parse()
        .map_err(|_| bad(flag, expected, text.to_string()))
}

fn parse_size(text: &str) -> Result<(u32, u32), CliError> {
    const EXPECTED: &str = "WIDTHxHEIGHT with both from 1 to 16384, such as 1280x720";
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
    match parsed {
        Some((w, h)) if (1..=MAX_SIDE).contains(&w) && (1..=MAX_SIDE).contains(&h) => Ok((w, h)),
        _ => Err(bad("--size", EXPECTED, text.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(args: &[&str]) -> Result<Options, CliError> {
        match parse(args.iter().map(|s| s.to_string()))? {
            Command::Run(o) => Ok(o),
            Command::Help => panic!("help"),
        }
    }

    #[test]
    fn defaults() {
        assert_eq!(run(&[]).unwrap(), Options::default());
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
        assert_eq!((o.width, o.height, o.frames), (640, 480, Some(5)));
        assert_eq!((o.fps, o.at, o.seed), (24.0, 2.5, 7));
        assert_eq!(o.out, Some(PathBuf::from("x")));
        assert_eq!(o.script, Some(PathBuf::from("s.txt")));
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
            &["--seed", "-1"],
            &["--out", ""],
            &["--script"],
            &["--frames"],
            &["--bogus"],
            &["--headless=yes"],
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
    }

    #[test]
    fn help() {
        assert_eq!(parse(["--help".to_string()]).unwrap(), Command::Help);
        assert!(usage("ex1").contains("--headless"));
    }
}
