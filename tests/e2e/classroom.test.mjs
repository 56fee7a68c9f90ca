// The page as a first-time reader meets it: the start panel's three ways in and a chart in
// the first screen, the preset menu naming the preset the form equals, and the what-if
// sliders moving section 1's fields with the theory and Figure 11 following.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { drawn, inkedPixels, pageForFile, shots } from './harness.mjs';

let page, server;
pageForFile({ ready: (s) => ({ page, server } = s) });

test('the first screen has the start panel with three ways in and a chart drawn on load', async () => {
  await page.setViewportSize({ width: 1280, height: 800 });
  await drawn(page, '#whatif-rf');
  assert.ok(await inkedPixels(page, '#whatif-rf') > 2000, 'the start chart has ink');
  const inFirstScreen = (sel) => page.$eval(sel, (el) => { const r = el.getBoundingClientRect(); return r.top >= 0 && r.bottom <= innerHeight && r.width > 0; });
  for (const sel of ['#start-paper', '#start-whatif', '#start-data']) {
    assert.ok(await inFirstScreen(sel), `${sel} is in the first 800 px`);
  }
  const chartTop = await page.$eval('#whatif-rf', (el) => el.getBoundingClientRect().top);
  assert.ok(chartTop < 800, `the chart starts in the first screen (${chartTop} px)`);
  // On a phone too: the three buttons in the first 844 px, and the chart starting there.
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(400);
  for (const sel of ['#start-paper', '#start-whatif', '#start-data']) {
    assert.ok(await inFirstScreen(sel), `${sel} is in a phone's first 844 px`);
  }
  const phoneTop = await page.$eval('#whatif-rf', (el) => el.getBoundingClientRect().top);
  assert.ok(phoneTop < 844 - 100, `the chart starts in a phone's first screen (${phoneTop} px)`);
  await page.setViewportSize({ width: 1280, height: 800 });
  // The paper's results: a run time once the default run is done, and one click runs Table 1.
  await drawn(page, '#fig9', { timeout: 60000 });
  assert.match(await page.textContent('#start-paper-time'), /^About [\d.]+ m?s here: four runs like the [\d.]+ m?s one below\.$/);
  await shots(page, null, 'start');
  await page.click('#start-paper');
  await page.waitForFunction(() => /computed in [\d.]+ m?s/.test(document.querySelector('#paper-status').textContent), null, { timeout: 120000 });
  assert.ok(await page.$$eval('table[data-result="table1"] tbody tr', (r) => r.length) >= 20);
  // The other two ways lead to the sliders and to the file chooser.
  assert.equal(await page.getAttribute('#start-whatif', 'href'), '#whatif');
  assert.equal(await page.getAttribute('#start-data', 'href'), '#data');
});

test('the preset menu names the preset the form equals, and "custom" once it differs', async () => {
  // The page opens on Table 1's setup for ρ = −0.13.
  assert.equal(await page.inputValue('#preset'), 'table1-rho-0.13');
  await page.fill('#f-rrw-rho', '0.2');
  assert.equal(await page.inputValue('#preset'), 'table1-rho0.2');
  await page.fill('#f-rrw-rho', '0.21');
  assert.equal(await page.inputValue('#preset'), '');
  await page.fill('#f-rrw-rho', '-0.13');
  assert.equal(await page.inputValue('#preset'), 'table1-rho-0.13');
});

async function slide(key, value) {
  await page.fill(`[data-slider-box="${key}"]`, String(value));
}

const panel = () => page.$eval('#whatif-numbers', (el) => ({ ...el.dataset, text: el.textContent }));

test('the sliders move section 1 and the theory, gain and Figure 11 follow', async () => {
  await page.setViewportSize({ width: 1280, height: 800 });
  await slide('gyros', 8);
  await slide('rrw_correlation', 0);
  await page.waitForFunction(() => document.querySelector('#whatif-numbers').textContent.startsWith('8 gyros'));
  // eq. 27 with ρ = 0: RF = √N.
  assert.ok(Math.abs(Number((await panel()).rf) - Math.sqrt(8)) < 1e-9);
  assert.equal(await page.inputValue('#f-rrw-rho'), '0');
  await slide('rrw_correlation', 0.3);
  await page.waitForFunction(() => Math.abs(Number(document.querySelector('#whatif-numbers').dataset.rf) - Math.sqrt(8 / 3.1)) < 1e-9);
  assert.match(await page.textContent('#whatif-rf-caption'), /ρ = 0\.3 and for uncorrelated gyros/);
  // N follows: 16 gyros, and section 4's answer uses them.
  await slide('gyros', 16);
  await page.waitForFunction(() => document.querySelector('#whatif-numbers').textContent.startsWith('16 gyros'));
  assert.ok(Math.abs(Number((await panel()).rf) - Math.sqrt(16 / (1 + 15 * 0.3))) < 1e-9);
  assert.match(await page.textContent('#theory-answer'), /^(16 gyros|Not possible)/);
  // ρ's slider stops inside the positive-definite range for N = 16.
  assert.ok(Number(await page.getAttribute('[data-slider="rrw_correlation"]', 'min')) > -1 / 15);
  // A lower √q_ω narrows the bandwidth; Figure 11 is redrawn.
  await slide('rrw_correlation', -0.05);
  await slide('gyros', 8);
  await slide('arw_deg_rt_h', 5);
  await slide('filter.sqrt_q_omega_deg_h_rt_s', 100);
  await page.waitForFunction(() => Number(document.querySelector('#whatif-numbers').dataset.bandwidthHz) > 0);
  const wide = Number((await panel()).bandwidthHz);
  await slide('filter.sqrt_q_omega_deg_h_rt_s', 10);
  await page.waitForFunction((w) => Number(document.querySelector('#whatif-numbers').dataset.bandwidthHz) < w, wide);
  assert.ok(await inkedPixels(page, '#whatif-fig11') > 2000);
  // The slider itself (not only its box) moves the field.
  await page.$eval('[data-slider="gyros"]', (el) => { el.value = '12'; el.dispatchEvent(new Event('input', { bubbles: true })); });
  assert.equal(await page.inputValue('#f-gyros'), '12');
  await page.waitForFunction(() => document.querySelector('#whatif-numbers').textContent.startsWith('12 gyros'));
  await shots(page, '#whatif', 'whatif');
  // A per-gyro list disables that slider and says so.
  await page.fill('#f-arw', '0.08, 0.09');
  assert.equal(await page.isDisabled('[data-slider="arw_deg_rt_h"]'), true);
  assert.equal(await page.getAttribute('[data-slider-box="arw_deg_rt_h"]', 'placeholder'), 'per gyro');
  await slide('arw_deg_rt_h', 0.0833);
  await slide('gyros', 8);
  await slide('rrw_correlation', -0.13);
  await slide('filter.sqrt_q_omega_deg_h_rt_s', 11500);
});

/** Figure 11's caption against the curve it captions (its CSV export): a −3 dB point at f
 * lies between the last grid frequency above −3 dB and the first at or below it; no point
 * means the magnitude never falls to −3 dB on the chart. */
async function fig11CaptionMatchesItsCurve(page) {
  const { readFileSync } = await import('node:fs');
  await drawn(page, '#fig11');
  // The live redraw for the last slider step has come back (until then the figure is marked
  // out of date, and its caption and curve may be of an earlier step).
  await page.waitForSelector('figure[data-chart="fig11"]:not([data-stale="true"])');
  const cap11 = await page.textContent('figure[data-chart="fig11"] figcaption');
  const [d11] = await Promise.all([page.waitForEvent('download'), page.click('[data-export-chart="fig11"]:nth-child(3)')]);
  // One table over the frequency grid: freq_hz, the magnitude, the phase.
  const [head, ...rows] = readFileSync(await d11.path(), 'utf8').trim().split('\n');
  assert.equal(head, 'freq_hz,|G(f)|: magnitude_db,|G(f)|: phase_deg');
  const curve = rows.map((r) => r.split(',').map(Number));
  const k = curve.findIndex(([, mag]) => mag <= -3);
  const at = /with its −3 dB point at ([0-9.e+−-]+) Hz/.exec(cap11);
  if (at === null) {
    assert.match(cap11, /no −3 dB point to mark/);
    assert.equal(k, -1, cap11);
  } else {
    const f = Number(at[1].replace('−', '-'));
    assert.ok(k > 0, `${cap11}: the exported curve never falls to −3 dB`);
    // The caption rounds to 3 significant figures.
    assert.ok(f >= curve[k - 1][0] * 0.995 && f <= curve[k][0] * 1.005, `${cap11} against ${curve[k - 1][0]}..${curve[k][0]} Hz`);
  }
}

test('Figure 2 and Figure 11 captions state what the charts show', async () => {
  // After the sliders of the tests above, then on a fresh page at the defaults.
  await fig11CaptionMatchesItsCurve(page);
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="true"]');
  await drawn(page, '#fig2');
  const cap2 = await page.textContent('figure[data-chart="fig2"] figcaption');
  const n = Number(/over the first (\d+) steps?/.exec(cap2)[1]);
  // The trace's own length: the P b1,b1 series of the drawn spec, read back from the CSV export.
  const { readFileSync } = await import('node:fs');
  const [d] = await Promise.all([page.waitForEvent('download'), page.click('[data-export-chart="fig2"]:nth-child(3)')]);
  // One table: time_s and a column per entry of P and of K.
  const lines = readFileSync(await d.path(), 'utf8').trim().split('\n');
  assert.ok(!lines.includes(''), 'one table');
  assert.equal(lines.length - 1, n, cap2);
  await fig11CaptionMatchesItsCurve(page);
  await shots(page, 'figure[data-chart="fig2"]', 'caption-fig2');
});
