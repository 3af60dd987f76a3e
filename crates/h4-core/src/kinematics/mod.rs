//! Kinematics of the H4: geometry, inverse and forward position, velocity and singularities.

mod assembly;
mod assembly_modes;
mod configuration;
mod fk;
mod ik;
mod robot;
mod singularity;
mod workspace;

pub use assembly::AssemblySide;
pub use assembly_modes::{AssemblyError, AssemblyMode, AssemblyModes, MAX_ASSEMBLY_MODES};
pub use configuration::{Configuration, SingularityError};
pub use fk::{FkError, FkSettings};
pub use ik::{Branch, IkError, WorkingMode};
pub use robot::{Leg, Robot, RobotPoints};
pub use singularity::SingularityMeasures;
pub use workspace::{WorkspaceCell, WorkspaceSlice};
