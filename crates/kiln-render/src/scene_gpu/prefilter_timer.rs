//! The GPU time of an environment's specular prefilter: a timestamp before its first
//! dispatch and one after its last, resolved in the same submission and read back only
//! when someone asks (`kiln bench` does, for a sweep of the sample counts), so uploading a
//! scene never waits for it.

use std::sync::OnceLock;

pub struct PrefilterTimer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    ms: OnceLock<Option<f64>>,
}

impl PrefilterTimer {
    /// `None` when the device has no timestamp queries.
    pub fn new(device: &wgpu::Device) -> Option<PrefilterTimer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let queries = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("prefilter timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(PrefilterTimer {
            queries,
            resolve: buffer(
                "prefilter timestamp resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                "prefilter timestamp read",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
            ms: OnceLock::new(),
        })
    }

    /// The timestamp writes of the `index`th of `count` passes: the first writes query 0 at
    /// its start, the last query 1 at its end.
    pub fn writes(
        &self,
        index: usize,
        count: usize,
    ) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        let (first, last) = (index == 0, index + 1 == count);
        (first || last).then_some(wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: first.then_some(0),
            end_of_pass_write_index: last.then_some(1),
        })
    }

    /// Record the resolve after the last pass, in the same encoder.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.queries, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 16);
    }

    /// Milliseconds from the start of the first dispatch to the end of the last, waiting
    /// for the GPU the first time; `None` if the read back fails.
    pub fn ms(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Option<f64> {
        *self.ms.get_or_init(|| {
            let (tx, rx) = std::sync::mpsc::channel();
            self.read.map_async(wgpu::MapMode::Read, .., move |r| {
                let _ = tx.send(r);
            });
            if device.poll(wgpu::PollType::wait_indefinitely()).is_err()
                || !matches!(rx.recv(), Ok(Ok(())))
            {
                return None;
            }
            let stamps: Vec<u64> = {
                let data = self.read.get_mapped_range(..).expect("just mapped");
                data.chunks_exact(8)
                    .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
                    .collect()
            };
            self.read.unmap();
            let period_ns = f64::from(queue.get_timestamp_period());
            Some(stamps[1].saturating_sub(stamps[0]) as f64 * period_ns / 1e6)
        })
    }
}
