//! One module per subcommand: flags, the library call, the output.

pub mod detect;
pub mod spectrum;
pub mod statics;
pub mod whisker;
