//! The documents that more than one program reads from a file: a bolt (the `bolt`
//! program's JSON), for `raytrace --bolt` and `storm --bolt`. Read bounded and
//! interruptible (`shell::input_file`), with every number checked.

use std::path::Path;

use anyhow::Context;

/// Reads a bolt file, with every number checked.
pub fn load_bolt(path: &Path) -> anyhow::Result<lightning::Bolt> {
    let text = crate::shell::input_file::read_text(path)?;
    let document = lightning::document::BoltDocument::parse(&text)
        .with_context(|| format!("{}", path.display()))?;
    Ok(document.bolt())
}
