//! Sensor health.
