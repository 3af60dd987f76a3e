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

    /// The four-vectors of a CSV row, in [`Self::CSV_HEADER`]'s order.
    fn csv_vectors(&self) -> [DVec4; 8] {
        [
            self.theta,
            self.theta_d,
            self.joint_error(),
            self.theta_dot,
            self.torque,
            self.torque_d,
            self.pose.to_vec4(),
            self.pose_d.to_vec4(),
        ]
    }

    /// One CSV line matching [`Self::CSV_HEADER`].
    pub fn csv_row(&self) -> String {
        let mut fields: Vec<String> = vec![format!("{:.6}", self.t_s)];
        for v in self.csv_vectors() {
            fields.extend(v.to_array().iter().map(|x| format!("{x:.9e}")));
        }
        fields.extend(self.saturated.iter().map(|s| u8::from(*s).to_string()));
        fields.push(format!("{:.3e}", self.closure_error_m));
        fields.join(",")
    }

    /// One CSV line matching [`Self::CSV_HEADER`], each number to `digits` significant digits
    /// (1 to 17), written as a plain decimal where that reads well (1e-4 ≤ |x| < 1e6) — for a
    /// person opening the file in a spreadsheet; [`Self::csv_row`] keeps every digit that
    /// matters for comparing runs.
    pub fn csv_row_readable(&self, digits: usize) -> String {
        let digits = digits.clamp(1, 17);
        let mut out = significant(self.t_s, digits.max(7));
        for x in self.csv_vectors().iter().flat_map(|v| v.to_array()) {
            out.push(',');
            out.push_str(&significant(x, digits));
        }
        for s in self.saturated {
            out.push_str(if s { ",1" } else { ",0" });
        }
        out.push(',');
        out.push_str(&significant(self.closure_error_m, 3));
        out
    }
}

/// `x` to `digits` significant digits: plain where 1e-4 ≤ |x| < 1e6 (trailing zeros dropped),
/// else in e-notation; a non-finite value as "nan"/"inf" (never written by a run that ran).
fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        return format!("{x}").to_lowercase();
    }
    let exponent = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&exponent) {
        return format!("{x:.*e}", digits - 1);
    }
    let decimals = usize::try_from(digits as i32 - 1 - exponent).unwrap_or(0);
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_read_well() {
        assert_eq!(significant(0.000_547_361_2, 6), "0.000547361");
        assert_eq!(significant(-4.981_234_5, 6), "-4.98123");
        assert_eq!(significant(-0.52, 6), "-0.52");
        assert_eq!(significant(1.5e-9, 3), "1.50e-9");
        assert_eq!(significant(0.0, 6), "0");
        assert_eq!(significant(123_456.7, 6), "123457");
        assert_eq!(significant(f64::NAN, 6), "nan");
    }

    #[test]
    fn readable_row_has_every_column() {
        let r = StepRecord {
            t_s: 0.001,
            theta: DVec4::splat(0.1),
            theta_dot: DVec4::ZERO,
            theta_d: DVec4::splat(0.1),
            theta_dot_d: DVec4::ZERO,
            torque: DVec4::splat(-1.25),
            torque_d: DVec4::ZERO,
            command: DVec4::ZERO,
            pose: PlatePose::default(),
            pose_d: PlatePose::default(),
            saturated: [true, false, false, false],
            over_speed: [false; 4],
            closure_error_m: 1e-13,
        };
        let row = r.csv_row_readable(6);
        let columns = StepRecord::CSV_HEADER.split(',').count();
        assert_eq!(row.split(',').count(), columns, "{row}");
        assert_eq!(row.split(',').count(), r.csv_row().split(',').count());
        assert!(row.starts_with("0.001,0.1,"), "{row}");
        assert!(row.contains(",-1.25,"), "{row}");
    }
}
