//! One module per subcommand: flags, the library call, the output.

pub mod statics;
pub mod video;
pub mod whisker;
