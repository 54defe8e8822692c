//! Per-pass GPU times from timestamp queries: two queries per pass, resolved and read back
//! once per frame. A query set holds at most `QUERIES_PER_SET` queries, so a graph of
//! thousands of passes is timed across several sets.

use crate::Gpu;
use crate::commands::QUERIES_PER_SET;

pub struct PassTimer {
    query_sets: Vec<wgpu::QuerySet>,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    capacity: u32,
}

impl PassTimer {
    /// `None` when the adapter has no timestamp queries.
    pub fn new(gpu: &Gpu, passes: u32) -> Option<PassTimer> {
        if !gpu.timestamps || passes == 0 {
            return None;
        }
        let count = passes * 2;
        let query_sets = (0..count.div_ceil(QUERIES_PER_SET))
            .map(|i| {
                gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("kiln pass timestamps"),
                    ty: wgpu::QueryType::Timestamp,
                    count: (count - i * QUERIES_PER_SET).min(QUERIES_PER_SET),
                })
            })
            .collect();
        let bytes = u64::from(count) * 8;
        let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("kiln timestamp resolve"),
            size: bytes,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let read = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("kiln timestamp read"),
            size: bytes,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Some(PassTimer {
            query_sets,
            resolve,
            read,
            capacity: passes,
        })
    }

    pub fn query_sets(&self) -> &[wgpu::QuerySet] {
        &self.query_sets
    }

    /// Record the resolve at the end of the frame's encoder. Each set lands at its own
    /// offset, a multiple of 32 KiB and so of the 256 bytes a resolve needs.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder, passes: u32) {
        let n = passes.min(self.capacity) * 2;
        for (i, set) in self.query_sets.iter().enumerate() {
            let first = i as u32 * QUERIES_PER_SET;
            if first >= n {
                break;
            }
            let count = (n - first).min(QUERIES_PER_SET);
            encoder.resolve_query_set(set, 0..count, &self.resolve, u64::from(first) * 8);
        }
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, u64::from(n) * 8);
    }

    /// Milliseconds per pass, after the frame's commands were submitted.
    pub fn read_ms(&self, gpu: &Gpu, passes: u32) -> Vec<f64> {
        let n = u64::from(passes.min(self.capacity) * 2);
        let (tx, rx) = std::sync::mpsc::channel();
        self.read.map_async(wgpu::MapMode::Read, ..n * 8, move |r| {
            let _ = tx.send(r);
        });
        if gpu
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .is_err()
            || !matches!(rx.recv(), Ok(Ok(())))
        {
            return Vec::new();
        }
        let period_ns = f64::from(gpu.queue.get_timestamp_period());
        let ms = {
            let data = self.read.get_mapped_range(..n * 8).expect("just mapped");
            let stamps: Vec<u64> = data
                .chunks_exact(8)
                .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect();
            stamps
                .chunks_exact(2)
                .map(|p| p[1].saturating_sub(p[0]) as f64 * period_ns / 1e6)
                .collect()
        };
        self.read.unmap();
        ms
    }
}
