// Section 2: a user's own file, analysed by the same sections as a simulation. The file is
// read here and handed to the worker; nothing is sent anywhere.
import { run } from './compute.js';
import { fmt, table } from './render.js';
import { showAnalysis } from './sim-section.js';

let file = null;

// Refused before reading: a larger file cannot hold a record within the page's limit of
// 5·10⁷ values without being mostly padding, and reading it would take the tab's memory.
export const MAX_FILE_BYTES = 1024 * 1024 * 1024;

function summaryRows(name, d) {
  const rows = [
    ['file', name],
    ['format', d.format === 'npy' ? '.npy' : `CSV (${d.delimiter?.toLowerCase() ?? '?'} delimiter, ${d.has_header ? 'with' : 'without'} a header)`],
    ['channels', d.names.join(', ')],
    ['samples per channel', d.samples],
    ['sample rate (Hz)', `${fmt(d.sample_rate_hz)} (${d.rate_from_time ? 'from the time column' : 'as given'})`],
    ['duration (s)', d.duration_s],
    ['rows left out (NaN or infinity)', d.dropped_lines.length ? `${d.dropped_lines.length}: lines ${d.dropped_lines.slice(0, 12).join(', ')}${d.dropped_lines.length > 12 ? ', …' : ''}` : 'none'],
  ];
  if (d.identified) {
    rows.push(['filter model (identified) ARW °/√h', d.identified.arw_deg_rt_h.map(fmt).join(', ')]);
    rows.push(['filter model (identified) RRW °/h^1.5', d.identified.rrw_deg_h_rt_h.map(fmt).join(', ')]);
  } else {
    rows.push(['fusion', 'not run: see the notes in the Allan section']);
  }
  return rows;
}

async function analyse(form, status) {
  const err = form.querySelector('[data-err="rate"]');
  err.textContent = '';
  const rateText = form.querySelector('#data-rate').value.trim();
  let rate = null;
  if (rateText !== '') {
    rate = Number(rateText);
    if (!(Number.isFinite(rate) && rate > 0)) {
      err.textContent = 'sample rate: a positive number of Hz';
      return;
    }
  }
  const qText = document.querySelector('[data-key="filter.sqrt_q_omega_deg_h_rt_s"]').value.trim();
  const sqrtQ = Number(qText || '11500');
  status.classList.remove('error');
  status.textContent = `Reading and analysing ${file.name}…`;
  const t0 = performance.now();
  try {
    const bytes = new Uint8Array(await file.arrayBuffer());
    const r = await run({ kind: 'data', bytes, rate, drop: form.querySelector('#data-drop').checked, sqrtQ }, 'main', [bytes.buffer]);
    showAnalysis(r.analysis, `your file ${file.name}`);
    table('data-summary', { head: ['', file.name], rows: summaryRows(file.name, r.data) });
    status.textContent = `Read ${r.data.names.length} channel(s) × ${r.data.samples.toLocaleString('en')} samples and analysed them in ${(performance.now() - t0).toFixed(0)} ms.`;
  } catch (e) {
    if (e.cancelled) return; // superseded by a newer job, which reports for itself
    status.classList.add('error');
    status.textContent = `${file.name}: ${e.message} (the results shown before are kept).`;
    if (/sample rate/.test(e.message)) err.textContent = e.message;
  }
}

export function setup() {
  const form = document.getElementById('data-form');
  const status = document.getElementById('data-status');
  const input = document.getElementById('data-file');
  const drop = document.getElementById('drop');
  const button = document.getElementById('data-analyse');
  const take = (f) => {
    if (!f) return;
    if (f.size > MAX_FILE_BYTES) {
      status.classList.add('error');
      status.textContent = `${f.name}: ${(f.size / 2 ** 30).toFixed(2)} GiB is above the page's limit of 1 GiB per file (and 5·10⁷ values per record); split or decimate the log, or use the gyroarray CLI (limit 2.5·10⁸ values). The results shown before are kept.`;
      return;
    }
    file = f;
    button.disabled = false;
    analyse(form, status);
  };
  input.addEventListener('change', () => take(input.files[0]));
  drop.addEventListener('dragover', (ev) => { ev.preventDefault(); drop.classList.add('over'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', (ev) => {
    ev.preventDefault();
    drop.classList.remove('over');
    take(ev.dataTransfer.files[0]);
  });
  form.addEventListener('submit', (ev) => { ev.preventDefault(); if (file) analyse(form, status); });
}
