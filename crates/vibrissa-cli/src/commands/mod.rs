//! One module per subcommand: flags, the library call, the output.

pub mod fit;
pub mod statics;
pub mod whisker;
