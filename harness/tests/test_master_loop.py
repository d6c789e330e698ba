"""The master's loop shortcuts give the records of the plain calls bit for bit."""

import numpy as np

from steering_harness import CoSimulation
from steering_harness.drivers import ConstantRadiusDriver, SteadyStateModel


def _ramp_run(fmu_path, scheduled: bool) -> np.ndarray:
    h, block, speeds = 2e-3, 3, [10.0 + 0.05 * n for n in range(40)]
    with CoSimulation(fmu_path, speed=10.0, duration=(50 + block * len(speeds)) * h, step_size=h) as sim:
        model = SteadyStateModel(overall_ratio=sim.steering.overall_ratio, wheelbase=2.72, stability_factor=0.002)
        driver = ConstantRadiusDriver(100.0, model, step_size=h, speed=sim.speed)
        sim.advance(50, driver)
        if scheduled:
            sim.advance_at_speeds(speeds, block, driver, lambda speed: setattr(driver, "speed", speed))
        else:
            for speed in speeds:
                sim.set_speed(speed)
                driver.speed = sim.speed
                sim.advance(block, driver)
        assert sim.speed == speeds[-1]
        return sim.history()


def test_a_speed_schedule_is_set_speed_and_advance_block_by_block(fmu_path):
    plain, scheduled = _ramp_run(fmu_path, False), _ramp_run(fmu_path, True)
    assert plain.tobytes() == scheduled.tobytes()
