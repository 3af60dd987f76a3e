//! Kinematics of the H4: geometry, inverse and forward position, velocity and singularities.

mod assembly;
mod assembly_modes;
mod configuration;
mod fk;
mod ik;
mod limits;
mod robot;
mod singularity;
mod transmission;
mod workspace;

pub use assembly::AssemblySide;
pub use assembly_modes::{AssemblyError, AssemblyMode, AssemblyModes, MAX_ASSEMBLY_MODES};
pub use configuration::{Configuration, SingularityError};
pub use fk::{FkError, FkSettings};
pub use ik::{Branch, IkError, WorkingMode};
pub use limits::LimitViolation;
pub(crate) use robot::LEG_JOINT;
pub use robot::{Leg, Robot, RobotPoints};
pub use singularity::{SingularityMeasures, PLATE_ROLL_BAND_M, PLATE_ROLL_BAND_RAD};
pub use transmission::{Semiaxis, Transmission};
pub use workspace::{SlicePlane, WorkspaceCell, WorkspaceError, WorkspaceSlice, MAX_SLICE_CELLS};
