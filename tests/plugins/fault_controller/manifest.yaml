name: fault_controller
kind: motion_controller
version: 1.0.0
summary: Fault injection - a controller that returns NaN commands or never arrives.
