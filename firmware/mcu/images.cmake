# The Cortex-M images: name, plant and reference controller. Read by the host build (which
# generates each image's configuration header with hil-mcu-config) and by the cross build
# (firmware/mcu/CMakeLists.txt), once per board. Each image also has a variant,
# <name>_sensor_trigger, that runs the controller on every sensor frame instead of on the control
# timer (the replay test, and a rig that paces the control loop itself).
set(HIL_MCU_IMAGES rwp_lqr rwp_swing_up cart_state_feedback robot_lqr robot_paper)
set(HIL_MCU_rwp_lqr plant rwp controller lqr)
set(HIL_MCU_rwp_swing_up plant rwp controller swing_up)
set(HIL_MCU_cart_state_feedback plant cart_pendulum controller state_feedback)
set(HIL_MCU_robot_lqr plant two_wheeled_robot controller lqr)
set(HIL_MCU_robot_paper plant two_wheeled_robot controller paper)

# The budget every image is held to (docs/firmware.md "Budget"): the linker regions are cut to
# it, and tools/image_budget.py fails the build when the worst static stack exceeds the stack.
set(HIL_MCU_FLASH_BUDGET 65536)
set(HIL_MCU_RAM_BUDGET 16384)
set(HIL_MCU_STACK_SIZE 4096)
