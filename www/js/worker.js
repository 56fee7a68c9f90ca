// Module worker: computes with its own instance of the wasm module and transfers typed
// arrays back. It never draws (plotters-canvas needs the main thread's canvas).
import init, { Simulation } from '../pkg/gyroarray_web.js';

const ready = init();

async function sha256Hex(text) {
  const digest = await crypto.subtle.digest('SHA-256', new TextEncoder().encode(text));
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

const jobs = {
  async simulate({ config }) {
    const sim = new Simulation(config);
    try {
      const n = sim.gyros();
      const len = sim.samples();
      const data = new Float64Array(n * len);
      for (let i = 0; i < n; i++) data.set(sim.channel(i), i * len);
      return { value: { gyros: n, samples: len, rate: sim.sampleRateHz(), data }, transfer: [data.buffer] };
    } finally {
      sim.free();
    }
  },
  async csv({ config }) {
    const sim = new Simulation(config);
    try {
      const text = sim.csv();
      return { value: { text, sha256: await sha256Hex(text) }, transfer: [] };
    } finally {
      sim.free();
    }
  },
};

self.onmessage = async (ev) => {
  const { id, job } = ev.data;
  try {
    await ready;
    const handler = jobs[job.kind];
    if (!handler) throw new Error(`unknown job '${job.kind}'`);
    const { value, transfer } = await handler(job);
    self.postMessage({ id, ok: true, result: value }, transfer);
  } catch (e) {
    self.postMessage({ id, ok: false, error: e instanceof Error ? e.message : String(e) });
  }
};
