// Exports that line up: each result table has its own CSV button, named by what it exports,
// whose every row has the header's number of fields; the Allan CSV is one tidy table; and
// no export button is named only by its format.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { drawn, pageForFile } from './harness.mjs';

let page;
pageForFile({ chart: '#fig9', ready: (s) => ({ page } = s) });

/** RFC 4180 fields of each line of `text`. */
function parseCsv(text) {
  const rows = [];
  let row = [], field = '', quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; i++; } else if (c === '"') quoted = false; else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { row.push(field); field = ''; } else if (c === '\n') { row.push(field); rows.push(row); row = []; field = ''; } else field += c;
  }
  if (field !== '' || row.length) { row.push(field); rows.push(row); }
  return rows;
}

/** Overlapping Allan deviation of rates `y` at m samples per cluster, from its definition:
 * √(½⟨(ȳ₂ − ȳ₁)²⟩) over every pair of adjacent cluster means, slid one sample at a time. */
function oadev(y, m) {
  let [a, b, sum] = [0, 0, 0];
  for (let i = 0; i < m; i++) { a += y[i]; b += y[i + m]; }
  for (let k = 0; k + 2 * m <= y.length; k++) {
    sum += ((b - a) / m) ** 2;
    a += y[k + m] - y[k];
    b += y[k + 2 * m] - y[k + m];
  }
  return Math.sqrt(sum / (2 * (y.length - 2 * m + 1)));
}

async function downloaded(selector) {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  return readFileSync(await d.path(), 'utf8');
}

async function paperButton(name) {
  await page.evaluate(() => { document.querySelector('#paper-status').textContent = ''; });
  await page.click(`[data-preset="${name}"]`);
  await page.waitForFunction(() => /computed|failed/.test(document.querySelector('#paper-status').textContent), null, { timeout: 180000 });
}

test('every table\'s CSV button exports its table with the header\'s field count in every row', async () => {
  await paperButton('table1');
  await paperButton('table5');
  const names = await page.$$eval('table.result', (ts) => ts.filter((t) => t.rows.length > 0).map((t) => t.dataset.result));
  assert.ok(names.includes('noise-terms') && names.includes('table1') && names.includes('table5'), names.join());
  for (const name of names) {
    const sel = `[data-export-table="${name}"]`;
    assert.equal(await page.$$eval(sel, (b) => b.length), 1, `one button for ${name}`);
    assert.match(await page.textContent(sel), / as CSV$/, name);
    const rows = parseCsv(await downloaded(sel));
    const bodyRows = await page.$$eval(`table[data-result="${name}"] tbody tr`, (r) => r.length);
    assert.equal(rows.length, bodyRows + 1, `${name}: a header and one line per row`);
    for (const [i, r] of rows.entries()) assert.equal(r.length, rows[0].length, `${name} line ${i + 1}: ${r.length} fields, header ${rows[0].length}`);
  }
  // Table 1: the paper's rows leave the std. error cells empty instead of shifting values.
  const t1 = parseCsv(await downloaded('[data-export-table="table1"]'));
  const col = t1[0].indexOf('ARW (°/√h) std. error');
  assert.ok(col > 0, t1[0].join());
  const paperRow = t1.find((r) => /paper/.test(r[0]));
  assert.equal(paperRow[col], '');
  assert.ok(Number(paperRow[col + 1]) > 0, 'the paper\'s bias drift sits under bias drift');
});

test('the Allan CSV is one tidy table: column, tau_s, adev, lo, hi, n', async () => {
  const rows = parseCsv(await downloaded('[data-export-chart="fig9"]:nth-child(3)'));
  assert.deepEqual(rows[0], ['column', 'tau_s', 'adev', 'lo', 'hi', 'n']);
  // gyro_1's curve is the overlapping Allan deviation of the run's own CSV, in °/h.
  const run = parseCsv(await downloaded('#export-csv')).filter((r) => r.length > 1);
  const y = run.slice(1).map((r) => Number(r[run[0].indexOf('gyro_1')]));
  const dt = Number(run[2][0]) - Number(run[1][0]);
  for (const r of rows.slice(1).filter((r) => r[0] === 'gyro_1')) {
    const m = Math.round(Number(r[1]) / dt);
    const want = oadev(y, m) * 3600;
    assert.ok(Math.abs(Number(r[2]) / want - 1) < 1e-9, `τ ${r[1]}: ${r[2]} against ${want}`);
    assert.equal(Number(r[5]), y.length - 2 * m + 1, `τ ${r[1]}: n`);
  }
  const labels = new Set(rows.slice(1).map((r) => r[0]));
  assert.ok(labels.has('gyro_1') && labels.size >= 9, [...labels].join());
  for (const r of rows.slice(1)) {
    assert.equal(r.length, 6);
    assert.ok(Number(r[1]) > 0 && Number(r[2]) > 0 && Number.isInteger(Number(r[5])) && Number(r[5]) > 0, r.join());
  }
});

test('no export button is named only by its format', async () => {
  const names = await page.$$eval('.exports button', (bs) => bs.map((b) => b.getAttribute('aria-label') ?? b.textContent));
  assert.ok(names.length > 20);
  for (const n of names) {
    assert.doesNotMatch(n, /^(PNG|SVG|CSV|CSV data|Table CSV)$/, n);
    // Nor by the page's internal id ("Table noise-terms"), nor with a channel's name recased.
    assert.doesNotMatch(n, /^Table [a-z]/, n);
    assert.doesNotMatch(n, /^Gyro_/, n);
  }
  assert.ok(names.includes('The noise terms as CSV'), names.join(' | '));
  assert.ok(names.includes('Figure 9 / 13 as PNG'), names.join(' | '));
});

test('a figure\'s chart and table CSVs have their own names; Figure 5\'s CSV has time since the start and says what an envelope is', async () => {
  await drawn(page, '#fig4');
  const save = async (sel) => {
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(sel)]);
    return { name: d.suggestedFilename(), text: readFileSync(await d.path(), 'utf8') };
  };
  const chart = await save('[data-export-chart="fig4"]:nth-child(3)');
  const table = await save('[data-export-table="fig4"]');
  assert.notEqual(chart.name, table.name);
  const lines = (await save('[data-export-chart="fig5a"]:nth-child(3)')).text.trim().split('\n');
  const envelope = lines[0].startsWith('#');
  const rows = parseCsv(lines.slice(envelope ? 1 : 0).join('\n'));
  assert.equal(Number(rows[1][0]), 0, 'the first row is at the first sample');
  assert.ok(Number(rows[2][0]) > 0 && Number(rows.at(-1)[0]) < 1e6, rows.at(-1)[0]);
  // The samples themselves, or the envelope of the run's samples, saying how many.
  const samples = parseCsv(await downloaded('#export-csv')).filter((r) => r.length > 1).length - 1;
  assert.ok(envelope || rows.length - 1 === samples, `${rows.length - 1} rows of ${samples} samples`);
  if (envelope) {
    assert.match(lines[0], new RegExp(`min/max envelope: the ${samples} samples of each series`));
    rows[0].slice(1).forEach((h, i) => assert.ok(h.endsWith(i % 2 ? ' max' : ' min'), h));
    for (const r of rows.slice(1)) {
      for (let i = 1; i < r.length; i += 2) assert.ok(Number(r[i]) <= Number(r[i + 1]), r.join());
    }
  }
});
