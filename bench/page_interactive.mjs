// The paper page's 3-D view: milliseconds from navigation to the first drawn, interactive view
// (the view's own data-ready-ms, performance.now() when it is drawn), in headless Debian chromium
// with WebGL on SwiftShader (the CPU), the browser already started; best and median of N loads,
// each in a fresh context. Usage: node bench/page_interactive.mjs PAGE.html [N]
import path from 'path';
import { fileURLToPath, pathToFileURL } from 'url';
import { createRequire } from 'module';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../web/package.json'));
const { chromium } = require('playwright-core');
const page = path.resolve(process.argv[2]);
const n = +(process.argv[3] || 5);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const times = [];
for (let k = 0; k < n; k++) {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const p = await ctx.newPage();
  await p.goto(pathToFileURL(page).href, { waitUntil: 'commit' });
  await p.waitForSelector('.view3d[data-ready="1"]', { timeout: 60000 });
  times.push(+(await p.$eval('.view3d', (e) => e.dataset.readyMs)));
  await ctx.close();
}
await browser.close();
times.sort((a, b) => a - b);
console.log(JSON.stringify({ best_ms: times[0], median_ms: times[Math.floor(times.length / 2)], loads: times }));
