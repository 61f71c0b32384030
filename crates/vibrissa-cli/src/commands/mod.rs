//! One module per subcommand: flags, the library call, the output.

pub mod modes;
pub mod statics;
pub mod whisk;
pub mod whisker;
