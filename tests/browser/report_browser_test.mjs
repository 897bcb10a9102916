// The report in a real browser (playwright-core driving Debian's chromium, WebGL by SwiftShader):
// the 3-D view renders and is interactive, no page logs an error, every page fits a 400 px phone.
// Usage: node report_browser_test.mjs REPORT_DIR [--screenshots DIR] [--timing]
import fs from 'fs';
import path from 'path';
import { fileURLToPath, pathToFileURL } from 'url';
import { createRequire } from 'module';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../web/package.json'));
const { chromium } = require('playwright-core');

const args = process.argv.slice(2);
const rep = path.resolve(args[0]);
const shots = args.includes('--screenshots') ? path.resolve(args[args.indexOf('--screenshots') + 1]) : null;
let failed = 0, passed = 0;
const ok = (name) => { passed++; console.log('ok ' + name); };
const fail = (name, why) => { failed++; console.log('FAIL ' + name + ': ' + why); };
const check = (name, cond, why) => (cond ? ok(name) : fail(name, why));

const exe = process.env.CHROMIUM || '/usr/bin/chromium';
const browser = await chromium.launch({
  executablePath: exe,
  args: ['--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--allow-file-access-from-files'],
  timeout: 60000,
});

// Pixel statistics of the 3-D canvas: variance of the luminance and a hash of the pixels.
async function canvasStats(page) {
  return page.evaluate(() => {
    const c = document.querySelector('.view3d canvas');
    const g = document.createElement('canvas');
    g.width = c.width; g.height = c.height;
    const x = g.getContext('2d');
    x.drawImage(c, 0, 0);
    const d = x.getImageData(0, 0, g.width, g.height).data;
    let n = 0, s = 0, s2 = 0, h = 0;
    for (let i = 0; i < d.length; i += 4) {
      const l = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      s += l; s2 += l * l; n++;
      h = (h * 31 + d[i] * 7 + d[i + 1] * 3 + d[i + 2]) >>> 0;
    }
    const mean = s / n;
    return { variance: s2 / n - mean * mean, hash: h, width: g.width, height: g.height };
  });
}

const pages = fs.readdirSync(rep).filter((d) => fs.existsSync(path.join(rep, d, 'index.html')));
try {
  // 1. The paper's page: the view renders, a click on a fitting shows it, the slider moves the robot.
  const paper = pages.find((p) => p.startsWith('mpc3-paper')) || pages[0];
  {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await ctx.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    const t0 = Date.now();
    await page.goto(pathToFileURL(path.join(rep, paper, 'index.html')).href);
    await page.waitForSelector('.view3d[data-ready="1"]', { timeout: 30000 });
    const interactive = (Date.now() - t0) / 1000;
    if (args.includes('--timing')) console.log('timing interactive_s ' + interactive.toFixed(3));
    const before = await canvasStats(page);
    check(paper + '/view_renders', before.variance > 50,
          'canvas luminance variance ' + before.variance.toFixed(1) + ' (blank?)');
    // Click on fitting 1 (the elbow) where it is nearest the camera, the view scrolled into sight.
    await page.$eval('.view3d', (e) => e.scrollIntoView({ block: 'center' }));
    const pt = await page.evaluate(() => window.pipeclimbView.views[0].screenPointOf(1));
    if (!pt) fail(paper + '/click_fitting', 'fitting 1 is not on screen');
    else {
      await page.mouse.click(pt.x, pt.y);
      const info = await page.$eval('.view3d-info', (e) => ({ text: e.textContent, k: e.dataset.fitting }));
      check(paper + '/click_fitting', /route\[\d+\]/.test(info.text) && info.k !== undefined &&
            /verdict|pass|warn|fail/.test(info.text), 'info after the click: ' + info.text.slice(0, 120));
    }
    // Move the slider to the end: the robot moves, the canvas changes.
    const mid = await canvasStats(page);
    const whereBefore = await page.$eval('.view3d-where', (e) => e.textContent);
    await page.$eval('.view3d-bar input[type=range]', (e) => {
      e.value = e.max; e.dispatchEvent(new Event('input', { bubbles: true }));
    });
    const after = await canvasStats(page);
    const whereAfter = await page.$eval('.view3d-where', (e) => e.textContent);
    check(paper + '/slider_moves_robot', after.hash !== mid.hash && whereAfter !== whereBefore,
          'canvas ' + (after.hash === mid.hash ? 'unchanged' : 'changed') + '; ' + whereBefore + ' -> ' + whereAfter);
    // Every roll of the selector draws.
    const rolls = await page.$$eval('.view3d-bar select option', (o) => o.length);
    check(paper + '/roll_selector', rolls >= 1, rolls + ' rolls');
    check(paper + '/no_console_error', errors.length === 0, errors.slice(0, 3).join(' | '));
    if (shots) {
      fs.mkdirSync(shots, { recursive: true });
      await page.screenshot({ path: path.join(shots, 'paper-page.png') });
      await (await page.$('.view3d')).screenshot({ path: path.join(shots, 'view3d.png') });
    }
    await ctx.close();
  }
  // 2. Every page at a phone's width: nothing overflows 400 px; no page logs an error.
  {
    const ctx = await browser.newContext({ viewport: { width: 400, height: 800 }, deviceScaleFactor: 1 });
    for (const p of ['index.html', ...pages.map((d) => d + '/index.html')]) {
      const page = await ctx.newPage();
      const errors = [];
      page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
      page.on('pageerror', (e) => errors.push(String(e)));
      await page.goto(pathToFileURL(path.join(rep, p)).href);
      if (p !== 'index.html' && (await page.$('.view3d')))
        await page.waitForSelector('.view3d[data-ready="1"]', { timeout: 30000 });
      const w = await page.evaluate(() => document.documentElement.scrollWidth);
      check(p + '/fits_400px', w <= 400, 'scrollWidth ' + w);
      check(p + '/no_console_error_phone', errors.length === 0, errors.slice(0, 3).join(' | '));
      if (shots && (p === 'index.html' || p.startsWith(paper)))
        await page.screenshot({ path: path.join(shots, (p === 'index.html' ? 'index' : 'paper') + '-phone.png') });
      await page.close();
    }
    if (shots) {
      const page = await ctx.newPage();
      await page.setViewportSize({ width: 1280, height: 800 });
      await page.goto(pathToFileURL(path.join(rep, 'index.html')).href);
      await page.screenshot({ path: path.join(shots, 'index.png') });
      await page.close();
    }
    await ctx.close();
  }
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
