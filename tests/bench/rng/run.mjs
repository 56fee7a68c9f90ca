// wasm side: node run.mjs FILE.wasm… — best of 5 runs of 16 M draws each, in V8 (Chromium's engine).
import { readFileSync } from 'node:fs';

for (const file of process.argv.slice(2)) {
  const { instance } = await WebAssembly.instantiate(readFileSync(file));
  const n = 16_000_000;
  for (const name of ['u64s', 'sim_u64s', 'normals', 'sim_normals']) {
    let best = Infinity;
    console.log(`wasm ${name}: value ${instance.exports[name](n)}`);
    for (let i = 0; i < 5; i++) {
      const t = performance.now();
      instance.exports[name](n);
      best = Math.min(best, performance.now() - t);
    }
    console.log(`wasm ${name}: ${(best * 1e6 / n).toFixed(2)} ns each (${file})`);
  }
}
