//! The shape of a firmware attitude loop: read sensors, step the controller,
//! write the motors, at a fixed rate — here against a trivial stand-in plant
//! (one rigid axis per channel, η̈ = V·u + disturbance), in f32 as on a
//! microcontroller. Run with `cargo run -p hexadob-control --example fixed_rate_loop`.
//!
//! On a real flight computer `read_sensors` would read the attitude
//! estimator, `write_motors` the ESC outputs, and the loop would wait on a
//! timer interrupt; nothing in the loop allocates or can fail.

use hexadob_control::{
    Attitude, AttitudeController, ControllerSettings, Measurement, MixerLimits, PidGains,
    Reference, RotorGeometry,
};
use nalgebra::Vector3;

/// Controller rate.
const RATE_HZ: f32 = 1000.0;

/// Stand-in plant: three decoupled axes, true input gain 1.9·V^N and a
/// constant disturbing acceleration (e.g. an offset centre of mass).
struct StandInPlant {
    eta_rad: Vector3<f32>,
    eta_dot_rad_s: Vector3<f32>,
    v_true: Vector3<f32>,
    disturbance_rad_s2: Vector3<f32>,
}

impl StandInPlant {
    fn read_sensors(&self) -> Measurement<f32> {
        Measurement {
            attitude: Attitude::Euler {
                eta_rad: self.eta_rad,
            },
            omega_b_rad_s: self.eta_dot_rad_s,
        }
    }

    /// The motors produce u from ω² (eq. 10); the plant integrates one period.
    fn write_motors(&mut self, u: &Vector3<f32>, dt_s: f32) {
        let acc = self.v_true.component_mul(u) + self.disturbance_rad_s2;
        self.eta_rad += self.eta_dot_rad_s * dt_s + acc * (0.5 * dt_s * dt_s);
        self.eta_dot_rad_s += acc * dt_s;
    }
}

fn main() {
    // Table 1's nominal input gain V^N (eq. 11).
    let v_nominal = Vector3::new(2.1989e-6_f32, 2.2050e-6, 6.0731e-9);
    // A gain K would come from `hexadob design`; a pole-placement PID gain
    // (triple pole at -6 rad/s roll/pitch, -3 rad/s yaw) stands in here.
    let k = PidGains::pole_placement(&v_nominal, &Vector3::new(6.0, 6.0, 3.0))
        .expect("positive gains")
        .to_gain_matrix();
    let mut settings = ControllerSettings::hexarotor_default(v_nominal, k);
    settings.observer.g_obs_rad_s = Vector3::new(15.0, 15.0, 10.0);
    settings.mixer = Some((
        RotorGeometry::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: 1200.0,
            speed_max_rad_s: 4200.0,
        },
    ));
    let mut controller = AttitudeController::new(settings).expect("valid settings");

    let mut plant = StandInPlant {
        eta_rad: Vector3::zeros(),
        eta_dot_rad_s: Vector3::zeros(),
        v_true: v_nominal * 1.9,
        disturbance_rad_s2: Vector3::new(0.8, -0.5, 0.1),
    };
    let hover_u_t = 6.0 * 8.68e6_f32; // 6 rotors at ω² = m g / (6 b)
    let dt_s = 1.0 / RATE_HZ;
    let setpoint = Vector3::new(10f32.to_radians(), -5f32.to_radians(), 20f32.to_radians());

    println!("   t_s   phi_deg theta_deg   psi_deg   omega1..6_rad_s");
    for tick in 0..(6.0 * RATE_HZ) as u32 {
        // 1. read sensors
        let measurement = plant.read_sensors();
        // 2. step the controller (a level hold for 1 s, then the setpoint)
        let p = if tick < RATE_HZ as u32 {
            Vector3::zeros()
        } else {
            setpoint
        };
        let command = controller.step(&measurement, &Reference::hold(p, hover_u_t), dt_s);
        // 3. write motors
        plant.write_motors(&command.u_applied, dt_s);

        if tick % 500 == 0 {
            let deg = plant.eta_rad.map(f32::to_degrees);
            let speeds: Vec<String> = command
                .omega_sq
                .iter()
                .map(|w2| format!("{:5.0}", w2.sqrt()))
                .collect();
            println!(
                "{:6.2} {:9.3} {:9.3} {:9.3}   {}{}",
                tick as f32 * dt_s,
                deg[0],
                deg[1],
                deg[2],
                speeds.join(" "),
                if command.flags.is_nominal() {
                    ""
                } else {
                    "  (flags raised)"
                }
            );
        }
    }
}
