//! choreo-motion: skeletons, poses and clips; forward kinematics; quaternion helpers.
//!
//! A [`Clip`] is a [`Skeleton`] (joints with parents, offsets and BVH channel layouts),
//! a frame time, and one [`Pose`] per frame (the root's position and a local rotation
//! quaternion per joint). Files come in through [`bvh`] (read and write), [`asf`]
//! (ASF/AMC, read) and [`load`] (by extension, folders included).
//!
//! ```
//! use choreo_motion::{forward_kinematics, Channel, Joint, Pose, Skeleton};
//! use glam::{DQuat, DVec3};
//!
//! let channels = vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
//! let skeleton = Skeleton::new(vec![
//!     Joint { name: "hip".into(), parent: None, offset: DVec3::ZERO, channels: channels.clone(), end_site: None },
//!     Joint { name: "knee".into(), parent: Some(0), offset: DVec3::new(0.0, -40.0, 0.0), channels, end_site: None },
//! ]).unwrap();
//! let mut pose = Pose::rest(&skeleton);
//! pose.rotations[0] = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
//! let world = forward_kinematics(&skeleton, &pose);
//! assert!((world[1].position - DVec3::new(40.0, 0.0, 0.0)).length() < 1e-9);
//! ```

pub mod anatomy;
pub mod asf;
pub mod bvh;
mod clip;
mod error;
pub mod ik;
pub mod inbetween;
pub mod load;
mod main_joints;
pub mod mocap;
pub mod quat;
pub mod reduce;
pub mod resample;
pub mod restore;
pub mod root;
mod skeleton;
pub mod stats;
pub mod synthetic;
pub mod up;

pub use clip::{
    forward_kinematics, global_positions, largest_step, Clip, FrameRef, GlobalTransform, Pose,
};
pub use error::{plain_io_error, Location, MotionError, Result, MAX_MESSAGE_CHARS};
pub use main_joints::{
    main_joint_map, normalise_name, role_of_name, side_of, MainJoint, NormalisedName, Side,
    MAIN_JOINTS,
};
pub use skeleton::{
    Channel, Joint, Skeleton, SkeletonError, SkeletonFileError, MAX_REST_DIFFERENCE_DEG,
};
