// Section 4's answers and the page's choices come from the core: "N gyros as good as M
// uncorrelated ones" with N from section 1 (eq. 27, with its bounds), Figure 4's settings,
// the presets' labels and the Monte Carlo's run limits.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { drawn, pageForFile, screenshot, shots } from './harness.mjs';

let page;
pageForFile({ ready: (s) => ({ page } = s) });

const answer = () => page.textContent('#theory-answer');
const rho = async () => {
  const v = await page.getAttribute('#theory-answer', 'data-rho');
  return v === null ? null : Number(v);
};

test('M = 0.5, M = 1 and the positive-definite limit have no ρ: the page says why instead of answering', async () => {
  await page.fill('#f-gyros', '8');
  const why = {
    // eq. (27) solved for ρ: (N/M − 1)/(N − 1) = 15/7 for N = 8, M = 0.5, above 1.
    0.5: new RegExp(`would need ρ = ${(15 / 7).toPrecision(4)}, and a correlation cannot exceed 1`),
    1: /M = 1 needs ρ = 1: .*singular/,
    // So large that ρ = −1/(N−1) in floating point.
    1e300: /on the limit −1\/\(N−1\) = -0\.1429/,
  };
  for (const [m, reason] of Object.entries(why)) {
    await page.fill('#t-m', String(m));
    assert.match(await answer(), /^Not possible: /, `M = ${m}`);
    assert.match(await answer(), reason, `M = ${m}`);
    assert.equal(await rho(), null, `M = ${m}`);
  }
  // Near the limit the answer shows enough digits to tell ρ from it.
  await page.fill('#t-m', '1e6');
  const near = await rho();
  assert.ok(near > -1 / 7 && Math.abs(near - (8 / 1e6 - 1) / 7) < 1e-15);
  const shown = Number(/ρ = (-?[\d.]+)/.exec(await answer())[1]);
  assert.ok(shown > -1 / 7, `shown ρ ${shown} lies inside the limit`);
  await page.fill('#t-m', '0.5');
  await shots(page, '#theory', 'theory-not-possible');
});

test('M = 4 with N = 8 gives eq. 27\'s ρ, and N follows section 1', async () => {
  // eq. (27): N gyros with ρ drift σ²(1 + (N−1)ρ)/N; M uncorrelated ones σ²/M.
  const expected = (n, m) => (n / m - 1) / (n - 1);
  await page.fill('#f-gyros', '8');
  await page.fill('#t-m', '4');
  assert.ok(Math.abs(await rho() - expected(8, 4)) < 1e-15, await answer());
  assert.match(await answer(), /^8 gyros with ρ = 0\.1429 /);
  await page.fill('#f-gyros', '4');
  await page.fill('#t-m', '8');
  assert.ok(Math.abs(await rho() - expected(4, 8)) < 1e-15, await answer());
  assert.match(await answer(), /^4 gyros .* −1\/\(N−1\) = -0\.3333\)\.$/);
  await page.fill('#f-gyros', '1');
  assert.match(await answer(), /^Not possible: with one gyro there is no correlation .*N ≥ 2/);
  await page.fill('#f-gyros', 'eight');
  assert.match(await answer(), /^Not possible: section 1's gyros N/);
  await page.fill('#f-gyros', '8');
  await screenshot(page.locator('#theory'), 'theory-answer');
});

test('Figure 4 starts from the paper\'s ρ, and the presets carry labels', async () => {
  assert.equal(await page.inputValue('#t-rhos'), '-0.1, -0.05, 0, 0.1, 0.3');
  await drawn(page, '#fig4');
  const options = await page.$$eval('#preset option', (os) => os.map((o) => [o.value, o.textContent]));
  assert.equal(options.length, 7);
  for (const [value, text] of options.slice(1)) assert.notEqual(text, value);
  assert.ok(options.some(([value]) => value === 'figure2'));
});

/** The module's limits (the core's), for `gyros` gyros. */
const coreLimits = (gyros) => page.evaluate(async (g) => JSON.parse((await import('./pkg/gyroarray_web.js')).limits(g)), gyros);

test('Figure 4\'s largest N, the ρ slider\'s lower end and the default √q_ω are the core\'s', async () => {
  const { figure4_n: n, sqrt_q_omega_deg_h_rt_s: sqrtQ } = await coreLimits();
  assert.equal(Number(await page.inputValue('#f-qw')), sqrtQ);
  const paperN = await page.inputValue('#t-nmax');
  // The core refuses N outside its range, and the page shows its message beside N.
  for (const bad of [n.min - 1, n.max + 1, 2.5]) {
    await page.fill('#t-nmax', String(bad));
    assert.equal(await page.textContent('[data-err="n_max"]'), `largest N: ${bad}; give a whole number from ${n.min} to ${n.max}`);
    assert.equal(await page.textContent('[data-err="rhos"]'), '');
  }
  await page.fill('#t-nmax', paperN);
  await page.fill('#t-rhos', '0.1, 1');
  assert.match(await page.textContent('[data-err="rhos"]'), /^ρ values: rho = 1 /);
  assert.equal(await page.textContent('[data-err="n_max"]'), '');
  await page.fill('#t-rhos', '-0.1, -0.05, 0, 0.1, 0.3');
  for (const gyros of [5, 12]) {
    await page.fill('#f-gyros', String(gyros));
    const { rho_lower: lower } = await coreLimits(gyros);
    assert.ok(Math.abs(lower + 1 / (gyros - 1)) < 1e-15, `−1/(N−1) for N = ${gyros}: ${lower}`);
    const min = Number(await page.getAttribute('#wi-rrw_correlation', 'min'));
    assert.ok(min > lower && min - lower < 2e-3, `slider min ${min} a step inside ${lower}`);
  }
  await page.fill('#f-gyros', '8');
});

test('the Monte Carlo refuses run counts outside the core\'s limits', async () => {
  for (const runs of ['1', '1001']) {
    await page.fill('#mc-runs', runs);
    await page.click('#mc-form button[type="submit"]');
    assert.equal(await page.textContent('[data-err="runs"]'), `runs: '${runs}' is not allowed; give a whole number from 2 to 1000`, runs);
  }
});

test('the record planner gives the CLI\'s length for section 1\'s model, and says why when it cannot', async () => {
  const { execFileSync, spawnSync } = await import('node:child_process');
  const { mkdtempSync, writeFileSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const { join } = await import('node:path');
  const { ROOT } = await import('./harness.mjs');
  await page.fill('#f-gyros', '4');
  const config = await page.evaluate(async () => (await import('/js/sim-section.js')).validatedConfig());
  assert.ok(config, 'section 1 is valid');
  const file = join(mkdtempSync(join(tmpdir(), 'gyroarray-plan-')), 'model.json');
  writeFileSync(file, config);
  for (const [term, precision] of [['arw', '0.05'], ['rho', '0.1']]) {
    await page.selectOption('#plan-term', term);
    await page.fill('#plan-precision', precision);
    await page.click('#plan-form button[type=submit]');
    const shown = Number(await page.getAttribute('#plan-answer', 'data-duration-s'));
    const cli = JSON.parse(execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'plan', '--config', file,
      '--term', term, '--precision', precision, '--json'], { cwd: ROOT }));
    assert.equal(shown, cli.duration_s, term);
    assert.match(await page.textContent('#plan-answer'), /^To estimate the .* record at least /);
    assert.ok((await page.textContent('#plan-notes')).startsWith('How: '));
    // Every output is planned, in the page's table as in the CLI's: the four gyros and the
    // combined output, or the six pairs.
    const rows = await page.$$eval('table[data-result="plan"] tbody tr', (trs) => trs.map((tr) => tr.children[0].textContent));
    assert.deepEqual(rows, cli.outputs.map((o) => o.output), term);
    assert.equal(rows.length, term === 'rho' ? 6 : 5, rows.join(' | '));
  }
  // The τ fields are planned for, as the CLI's --tau-min: the ARW fitted from τ = 1 s up.
  await page.selectOption('#plan-term', 'arw');
  await page.fill('#plan-precision', '0.05');
  await page.fill('#plan-tau-min', '1');
  await page.click('#plan-form button[type=submit]');
  const ranged = JSON.parse(execFileSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'plan', '--config', file,
    '--term', 'arw', '--precision', '0.05', '--tau-min', '1', '--json'], { cwd: ROOT }));
  assert.deepEqual(ranged.tau_range, { min_s: 1, max_s: null });
  assert.equal(Number(await page.getAttribute('#plan-answer', 'data-duration-s')), ranged.duration_s);
  await page.fill('#plan-tau-min', 'x');
  await page.click('#plan-form button[type=submit]');
  const refused = await page.textContent('#plan-form [data-err="tau_min"]');
  assert.match(refused, /^shortest τ: 'x' is not allowed; give a number of seconds/);
  // The CLI's flag is read by the same rule, with the same words.
  const cli = spawnSync('cargo', ['run', '-q', '-p', 'gyroarray-cli', '--', 'plan', '--config', file,
    '--term', 'arw', '--precision', '0.05', '--tau-min', 'x'], { cwd: ROOT, encoding: 'utf8' });
  assert.notEqual(cli.status, 0);
  assert.ok(cli.stderr.includes(`: ${refused}\n`), cli.stderr);
  await page.fill('#plan-tau-min', '');
  await screenshot(page.locator('#plan-form'), 'planner');
  await page.fill('#plan-precision', '2');
  await page.click('#plan-form button[type=submit]');
  assert.equal(await page.textContent('#plan-answer'),
    'Not possible: precision: 2 is not allowed; give a standard error between 0 and 1 (exclusive), e.g. 0.05 for 5 %');
  assert.equal(await page.getAttribute('#plan-answer', 'data-duration-s'), null);
  await page.fill('#plan-precision', 'abc');
  await page.click('#plan-form button[type=submit]');
  assert.equal(await page.textContent('[data-err="precision"]'), "standard error: 'abc' is not allowed; give a number, e.g. 0.05 for 5 %");
});
