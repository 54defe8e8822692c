//! What wgpu reports outside an error scope: errors nothing captured, and the loss of the
//! device. wgpu's default is to panic on an uncaptured error; here both are kept, and the
//! executor turns them into `RenderError`s at the end of the frame they happened in.

use std::sync::{Arc, Mutex};

#[derive(Clone, Default)]
pub struct DeviceHealth {
    uncaptured: Arc<Mutex<Vec<String>>>,
    lost: Arc<Mutex<Option<String>>>,
}

impl DeviceHealth {
    /// Install the handlers on `device`.
    pub fn watch(device: &wgpu::Device) -> DeviceHealth {
        let health = DeviceHealth::default();
        let uncaptured = health.uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            uncaptured
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .push(e.to_string());
        }));
        let lost = health.lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            *lost.lock().unwrap_or_else(|p| p.into_inner()) =
                Some(format!("{reason:?}: {message}"));
        });
        health
    }

    /// Errors captured by no scope since the last call.
    pub fn take_uncaptured(&self) -> Vec<String> {
        std::mem::take(&mut *self.uncaptured.lock().unwrap_or_else(|p| p.into_inner()))
    }

    /// Why the device was lost, if it was.
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }
}
