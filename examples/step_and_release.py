"""Step steer and release: SteeringSystem.fmu in a nonlinear single-track car, with fmpy.

    python examples/step_and_release.py [PNG] [--fmu PATH] [--speed KMH] [--angle DEG]

At 90 km/h the driver turns the steering wheel from 0 to 40 deg at 1 s (a 0.2 s ramp,
200 deg/s), holds it, and lets go at 4 s (driver.mode 2, 0 N.m). The car is written out
here, not taken from the harness: a single-track model whose front tyres each see their
own slip angle and saturate (magic formula), whose pneumatic trail falls off with slip,
and whose kingpin moments M = -F_y (t_p + t_m) go back into the FMU. ISO 8855: positive
means left. The FMU path: --fmu, else $STEERING_FMU, else target/fmu/SteeringSystem.fmu.
"""

import argparse
import math
import os
import pathlib

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[1]
G = 9.80665
CAR = dict(m=1920.0, a=1.20, b=1.52, Iz=3000.0, mu=0.9, C=1.3,
           Cf_wheel=50e3, Cr_axle=120e3, trail_p=0.025, trail_m=0.020, slip_no_trail=0.15)


def magic_formula(slip, load, cornering_stiffness):
    """Lateral tyre force (N) at slip angle (rad): D sin(C atan(B slip)), slope B C D at 0."""
    d = CAR["mu"] * load
    b = cornering_stiffness / (CAR["C"] * d)
    return d * np.sin(CAR["C"] * np.arctan(b * slip))


def car_forces(vy, r, left, right, speed):
    """Tyre forces (N), slip angles (rad) and kingpin moments (N.m, + steers that wheel left)."""
    a, b, m, L = CAR["a"], CAR["b"], CAR["m"], CAR["a"] + CAR["b"]
    front_load, rear_load = m * G * b / L / 2.0, m * G * a / L
    course_front = math.atan2(vy + a * r, speed)
    slip_left, slip_right = left - course_front, right - course_front
    f_left = magic_formula(slip_left, front_load, CAR["Cf_wheel"])
    f_right = magic_formula(slip_right, front_load, CAR["Cf_wheel"])
    f_rear = magic_formula(-math.atan2(vy - b * r, speed), rear_load, CAR["Cr_axle"])

    def trail(slip):  # pneumatic trail shrinks as the contact patch slides, plus caster trail
        return CAR["trail_p"] * max(0.0, 1.0 - abs(slip) / CAR["slip_no_trail"]) + CAR["trail_m"]

    moments = (-f_left * trail(slip_left), -f_right * trail(slip_right))
    lateral = f_left * math.cos(left) + f_right * math.cos(right)
    return lateral, f_rear, moments


def car_derivative(state, left, right, speed):
    """d(v_y, r)/dt of the single-track car and its lateral acceleration a_y = v_y_dot + V r."""
    vy, r = state
    front, rear, _ = car_forces(vy, r, left, right, speed)
    ay = (front + rear) / CAR["m"]
    return np.array([ay - speed * r, (CAR["a"] * front - CAR["b"] * rear) / CAR["Iz"]]), ay


def simulate(fmu_path, speed=90 / 3.6, angle=math.radians(40.0), step_at=1.0, ramp=0.2,
             release_at=4.0, stop=8.0, h=1e-3):
    """Runs the manoeuvre; returns a dict of arrays (SI units), one row per communication point."""
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu_path), modelIdentifier="SteeringSystem")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    outputs = ["steeringWheel.angle", "steeringWheel.torque", "wheel.angleLeft", "wheel.angleRight"]
    out_vr = [vr[n] for n in outputs]
    rows, state = [], np.zeros(2)
    left, right = slave.getReal([vr["wheel.angleLeft"], vr["wheel.angleRight"]])
    rate = angle / ramp
    k_step, k_ramp_end, k_release = (int(round(x / h)) for x in (step_at, step_at + ramp, release_at))
    for k in range(int(round(stop / h))):
        t = k * h
        _, _, (m_left, m_right) = car_forces(state[0], state[1], left, right, speed)
        if k == k_release:
            slave.setInteger([vr["driver.mode"]], [2])  # hands off from here on
        if k < k_release:
            # The command at t and, since it is a ramp, its rate: the FMU follows it exactly
            # inside the step instead of holding the value (a staircase).
            command = angle * min(1.0, max(0.0, (k - k_step) / (k_ramp_end - k_step)))
            slave.setReal([vr["driver.steeringWheelAngle"], vr["kingpin.momentLeft"], vr["kingpin.momentRight"]],
                          [command, m_left, m_right])
            slave.setRealInputDerivatives([vr["driver.steeringWheelAngle"]], [1],
                                          [rate if k_step <= k < k_ramp_end else 0.0])
        else:
            slave.setReal([vr["driver.steeringWheelTorque"], vr["kingpin.momentLeft"], vr["kingpin.momentRight"]],
                          [0.0, m_left, m_right])
        # Outputs at t after the inputs at t: steeringWheel.angle and .torque feed through.
        sw_angle, sw_torque, _, _ = slave.getReal(out_vr)
        _, ay = car_derivative(state, left, right, speed)
        rows.append((t, sw_angle, sw_torque, left, right, state[1], ay, m_left, m_right))
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        new_left, new_right = slave.getReal([vr["wheel.angleLeft"], vr["wheel.angleRight"]])
        # RK4 for the car over the same step, the wheel angles ramped from old to new.
        def f(tau, x):
            w = tau / h
            return car_derivative(x, left + w * (new_left - left), right + w * (new_right - right), speed)[0]
        k1 = f(0.0, state)
        k2 = f(h / 2, state + h / 2 * k1)
        k3 = f(h / 2, state + h / 2 * k2)
        k4 = f(h, state + h * k3)
        state = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        left, right = new_left, new_right
    slave.terminate()
    slave.freeInstance()
    names = ("time", "steeringWheelAngle", "steeringWheelTorque", "wheelAngleLeft", "wheelAngleRight",
             "yawRate", "lateralAcceleration", "kingpinMomentLeft", "kingpinMomentRight")
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(names)} | {"release_at": release_at, "speed": speed}


def plot(history, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t, deg = history["time"], np.degrees
    fig, axes = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    panels = [
        ([("steering wheel", deg(history["steeringWheelAngle"]))], "steering-wheel angle (deg)"),
        ([("left wheel", deg(history["wheelAngleLeft"])), ("right wheel", deg(history["wheelAngleRight"]))],
         "road-wheel angle (deg)"),
        ([("yaw rate", deg(history["yawRate"]))], "yaw rate (deg/s)"),
        ([("lateral acceleration", history["lateralAcceleration"])], "lateral acc. (m/s$^2$)"),
        ([("applied by the driver", history["steeringWheelTorque"])], "steering-wheel torque (N.m)"),
    ]
    for ax, (curves, label) in zip(axes, panels):
        for name, y in curves:
            ax.plot(t, y, label=name)
        ax.axvline(history["release_at"], color="grey", lw=0.8, ls="--")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.4)
        ax.legend(loc="upper right", fontsize=8)
    axes[0].annotate("release (hands off)", (history["release_at"], 0), xytext=(5, 5),
                     textcoords="offset points", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"Step steer {deg(history['steeringWheelAngle'].max()):.0f} deg and release at "
                 f"{history['speed'] * 3.6:.0f} km/h\nSteeringSystem.fmu with a nonlinear single-track car, 1 ms steps")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv=None):
    default_fmu = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu" / "SteeringSystem.fmu"
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("png", nargs="?", default=str(ROOT / "examples" / "step_and_release.png"))
    parser.add_argument("--fmu", default=os.environ.get("STEERING_FMU", str(default_fmu)))
    parser.add_argument("--speed", type=float, default=90.0, help="km/h")
    parser.add_argument("--angle", type=float, default=40.0, help="steering-wheel step, deg")
    args = parser.parse_args(argv)
    history = simulate(args.fmu, speed=args.speed / 3.6, angle=math.radians(args.angle))
    plot(history, args.png)
    t, r = history["time"], history["yawRate"]
    steady = (t > 3.5) & (t < history["release_at"])
    print(f"steady before release: yaw rate {math.degrees(r[steady].mean()):.2f} deg/s, "
          f"a_y {history['lateralAcceleration'][steady].mean():.2f} m/s2, "
          f"driver torque {history['steeringWheelTorque'][steady].mean():.2f} N.m")
    print(f"steering-wheel angle at release {math.degrees(history['steeringWheelAngle'][~(t < history['release_at'])][0]):.1f} deg, "
          f"at the end {math.degrees(history['steeringWheelAngle'][-1]):.2f} deg")
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
