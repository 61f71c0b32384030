//! One module per subcommand: flags, the library call, the output.

pub mod statics;
pub mod track;
pub mod video;
pub mod whisker;
