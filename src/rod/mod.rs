//! Closed-form equilibria of the Kirchhoff rod under an end force F·e_z.
//!
//! * [`end_loop`]: the localizing (end-loop) solution, finite-length and homoclinic, with its full 3-D
//!   centreline, tangent, curvature and moment, and the loop's writhe, extension deficit and bending energy.
pub mod end_loop;

pub use end_loop::{EndLoop, LoopForm};
