// SPDX-License-Identifier: Apache-2.0
// node view_page.mjs URL OUT_DIR — opens the built-in page of `duet view` in Debian's headless Chromium (WebGL
// through SwiftShader) with playwright-core, waits for the robot, takes two screenshots a second apart (OUT_DIR/
// view_a.png, view_b.png) and prints one line: "page\t<lit pixels A>\t<lit pixels B>\t<changed pixels>\t<frames>
// \t<in view A>\t<in view B>", counted on the WebGL canvas itself (copied to a 2D canvas): lit = differs from the
// background colour; in view = "inside/total" of the robot's link origins and the person's markers projected into the
// viewport (window.duetInView). WAIT_S (optional third argument): seconds between the two screenshots (default 1).
import { chromium } from "playwright-core";

const [url, out, waitArg] = process.argv.slice(2);
const waitMs = 1000 * (waitArg ? Number(waitArg) : 1);
const browser = await chromium.launch({
  executablePath: process.env.DUET_CHROMIUM || "/usr/bin/chromium",
  args: ["--headless=new", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-dev-shm-usage"],
});
try {
  const page = await browser.newPage({ viewport: { width: 960, height: 640 } });
  const logs = [];
  page.on("console", (m) => logs.push(m.text()));
  page.on("pageerror", (e) => logs.push("pageerror: " + e.message));
  // SwiftShader renders on the CPU: on a loaded 2-core machine loading three.js and the first frames take tens of
  // seconds (20 s measured idle, most of it Chromium's start and WebGL set-up), hence the generous limits.
  await page.goto(url, { timeout: 120000 });
  // "connected": the page runs and holds its WebSocket (a test may start the robot now and see it from its start).
  await page.waitForFunction(() => window.duetConnected === true, null, { timeout: 120000 });
  process.stdout.write("connected\n");
  await page.waitForFunction(() => window.duetReady === true, null, { timeout: 120000 }).catch((e) => {
    throw new Error(`the robot never appeared: ${e.message}; page log: ${logs.join(" | ")}`);
  });
  await page.waitForTimeout(300);  // a few rendered frames
  const grab = () => page.evaluate(() => {
    const src = document.querySelector("canvas");
    const c = document.createElement("canvas");
    c.width = src.width, c.height = src.height;
    const g = c.getContext("2d");
    g.drawImage(src, 0, 0);
    return Array.from(g.getImageData(0, 0, c.width, c.height).data);
  });
  const inView = () => page.evaluate(() => { const v = window.duetInView(); return `${v.inside}/${v.total}`; });
  const a = await grab();
  const viewA = await inView();
  await page.screenshot({ path: `${out}/view_a.png` });
  await page.waitForTimeout(waitMs);
  const b = await grab();
  const viewB = await inView();
  await page.screenshot({ path: `${out}/view_b.png` });
  const bg = [0x1d, 0x21, 0x26];
  let litA = 0, litB = 0, changed = 0;
  for (let i = 0; i < a.length; i += 4) {
    const offA = Math.abs(a[i] - bg[0]) + Math.abs(a[i + 1] - bg[1]) + Math.abs(a[i + 2] - bg[2]);
    const offB = Math.abs(b[i] - bg[0]) + Math.abs(b[i + 1] - bg[1]) + Math.abs(b[i + 2] - bg[2]);
    if (offA > 30) litA++;
    if (offB > 30) litB++;
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 30) changed++;
  }
  const frames = await page.evaluate(() => window.duetFrames);
  process.stdout.write(`page\t${litA}\t${litB}\t${changed}\t${frames}\t${viewA}\t${viewB}\n`);
} finally {
  await browser.close();
}
