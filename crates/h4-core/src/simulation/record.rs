//! What one plant step records.

use glam::DVec4;

use crate::pose::PlatePose;

/// The state of the simulation after one plant step (all SI, radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRecord {
    pub t_s: f64,
    pub theta: DVec4,
    pub theta_dot: DVec4,
    /// Desired θd(t), θ̇d(t): exact at controller samples, Hermite-interpolated between them.
    pub theta_d: DVec4,
    pub theta_dot_d: DVec4,
    /// Motor torque applied over the step (after saturation).
    pub torque: DVec4,
    /// τd of the simplified model at the last controller sample.
    pub torque_d: DVec4,
    /// Held velocity command θ̇_com.
    pub command: DVec4,
    pub pose: PlatePose,
    pub pose_d: PlatePose,
    /// Motors clipped at the torque limit during the step.
    pub saturated: [bool; 4],
    /// Motors turning faster than the rated speed (23.56 rad/s by default).
    pub over_speed: [bool; 4],
    /// Max ||B_iC_i| − M| of the plate pose (m).
    pub closure_error_m: f64,
}

impl StepRecord {
    /// θd − θ.
    pub fn joint_error(&self) -> DVec4 {
        self.theta_d - self.theta
    }

    /// Plate position error, desired minus actual (m).
    pub fn plate_error(&self) -> glam::DVec3 {
        self.pose_d.position - self.pose.position
    }

    /// Column names of [`Self::csv_row`].
    pub const CSV_HEADER: &'static str = "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,\
theta1_d_rad,theta2_d_rad,theta3_d_rad,theta4_d_rad,err1_rad,err2_rad,err3_rad,err4_rad,\
speed1_rad_s,speed2_rad_s,speed3_rad_s,speed4_rad_s,tau1_nm,tau2_nm,tau3_nm,tau4_nm,\
tau1_d_nm,tau2_d_nm,tau3_d_nm,tau4_d_nm,x_m,y_m,z_m,alpha_rad,x_d_m,y_d_m,z_d_m,alpha_d_rad,\
sat1,sat2,sat3,sat4,closure_error_m";

    /// One CSV line matching [`Self::CSV_HEADER`].
    pub fn csv_row(&self) -> String {
        let mut fields: Vec<String> = vec![format!("{:.6}", self.t_s)];
        let vecs = [
            self.theta,
            self.theta_d,
            self.joint_error(),
            self.theta_dot,
            self.torque,
            self.torque_d,
            self.pose.to_vec4(),
            self.pose_d.to_vec4(),
        ];
        for v in vecs {
            fields.extend(v.to_array().iter().map(|x| format!("{x:.9e}")));
        }
        fields.extend(self.saturated.iter().map(|s| u8::from(*s).to_string()));
        fields.push(format!("{:.3e}", self.closure_error_m));
        fields.join(",")
    }
}
