// The explore page in a real browser (Debian's Chromium, driven by
// puppeteer-core): load the page, see the figures, move the tessellation
// slider and see them change and the FLIP mean of that render, switch A/B,
// zoom, take a screenshot; then
// SIGTERM stops the server with exit 0. Usage: node explore.mjs SHADEDIFF
// (ctest runs it as Browser.Explore). Exits 1 on any failure, 77 (skipped)
// without puppeteer-core.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

// Without puppeteer-core (scripts/setup installs it here) the test is skipped: 77.
let puppeteer;
try {
  puppeteer = (await import('puppeteer-core')).default;
} catch (e) {
  console.log('browser: puppeteer-core is not installed (scripts/setup): skipped');
  process.exit(77);
}

const binary = process.argv[2];
if (!binary) throw new Error('usage: node explore.mjs path/to/shadediff');
const dir = mkdtempSync(join(tmpdir(), 'shadediff-browser-'));
const fail = (what) => { throw new Error(what); };

const server = spawn(binary, ['explore', 'teapot', '--port', '0', '--size', '160x120'],
                     { stdio: ['ignore', 'pipe', 'inherit'] });
let output = '';
const url = await new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error('no URL printed: ' + output)), 60000);
  server.stdout.on('data', (d) => {
    output += d;
    const m = output.match(/http:\/\/127\.0\.0\.1:\d+\//);
    if (m) { clearTimeout(timer); resolve(m[0]); }
  });
  server.on('exit', (code) => reject(new Error('explore exited ' + code + ': ' + output)));
});

const browser = await puppeteer.launch({
  executablePath: '/usr/bin/chromium',
  headless: true,
  userDataDir: join(dir, 'profile'),
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'],
});
let ok = false;
try {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url, { waitUntil: 'load' });
  const generation = () => page.$eval('body', (b) => Number(b.dataset.generation || 0));
  await page.waitForFunction(() => Number(document.body.dataset.generation || 0) >= 1, { timeout: 60000 });
  const figure = () => page.$eval('#interior', (r) => r.children[2].textContent);
  const before = await figure();
  if (!/^[0-9.e-]+$/.test(before)) fail('no interior RMSE shown: ' + before);
  const images = await page.$$eval('img.view', (is) => is.map((i) => i.complete && i.naturalWidth));
  if (images.some((w) => !w)) fail('an image did not load: ' + images);

  // The tessellation slider: the figures change.
  const g0 = await generation();
  await page.$eval('#tessellation', (s) => { s.value = '4'; s.dispatchEvent(new Event('input')); });
  await page.waitForFunction((g) => Number(document.body.dataset.generation) > g, { timeout: 60000 }, g0);
  const after = await figure();
  if (after === before) fail('the interior RMSE did not change with the tessellation: ' + after);
  const tess = await page.$eval('#tessellationValue', (s) => s.textContent);
  if (tess !== '4') fail('tessellation shown as ' + tess);

  // FLIP follows the render it belongs to.
  const g1 = await generation();
  await page.waitForFunction((g) => Number(document.body.dataset.flipGeneration) === g,
                             { timeout: 60000 }, g1);
  const flip = await page.$eval('#flip', (r) => r.children[1].textContent);
  if (!/^[0-9.e-]+$/.test(flip) || !(Number(flip) > 0 && Number(flip) < 1))
    fail('FLIP mean shown as ' + flip);

  // A/B: the first panel shows the reference, then the raster again.
  const src = () => page.$eval('#abImage', (i) => i.getAttribute('src'));
  if (!(await src()).includes('raster')) fail('A/B does not start on the raster image');
  await page.click('#ab');
  if (!(await src()).includes('reference')) fail('A/B did not switch to the reference');
  await page.click('#ab');
  if (!(await src()).includes('raster')) fail('A/B did not switch back');

  // Pixel zoom: 4x the image's own width.
  await page.select('#zoom', '4');
  const width = await page.$eval('#heatmap', (i) => [i.naturalWidth, i.clientWidth]);
  if (Math.abs(width[1] - 4 * width[0]) > 1) fail('zoom 4 shows ' + width[1] + ' px for ' + width[0]);

  const shot = join(dir, 'explore.png');
  await page.screenshot({ path: shot, fullPage: true });
  if (statSync(shot).size < 10000) fail('the screenshot is nearly empty');
  if (errors.length) fail('page errors: ' + errors.join('; '));
  console.log('browser: explore page: figures ' + before + ' -> ' + after +
              ' (tessellation 4), FLIP ' + flip + ', A/B, zoom, screenshot: ok');
  ok = true;
} finally {
  await browser.close();
  const code = await new Promise((resolve) => {
    const timer = setTimeout(() => { server.kill('SIGKILL'); resolve('hung'); }, 10000);
    server.removeAllListeners('exit');
    server.on('exit', (c) => { clearTimeout(timer); resolve(c); });
    server.kill('SIGTERM');
  });
  rmSync(dir, { recursive: true, force: true });
  if (code !== 0) { console.error('browser: explore did not stop cleanly on SIGTERM: ' + code); ok = false; }
}
process.exit(ok ? 0 : 1);
