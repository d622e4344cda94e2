// The page as web/test_web.py sees it: Debian's Chromium (headless, by
// playwright-core) opens URL in a 1400 × 900 viewport and waits, in real
// time, until the page has stopped or failed, or WAIT_MS have passed. Then
// it prints the page's #marsim-status data and title as JSON, and with
// PNG it also saves a screenshot of the page as it is then.
//
//   node web/look.mjs URL WAIT_MS [PNG]      (NODE_PATH finds playwright-core)
//
// Waiting on the page's own status, not Chromium's --virtual-time-budget:
// that flag's run, with --screenshot or --dump-dom, now and then never
// ends (a CI run lost 120 s to one), and a wait with a deadline always does.
import { launch, status, stopped } from "./page.mjs";

const [url, waitMs, png] = process.argv.slice(2);
const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await page.goto(url);
  let waited = "stopped";
  try {
    await stopped(page, true, Number(waitMs));
  } catch (e) {
    if (e.name !== "TimeoutError") throw e;
    waited = "timeout";
  }
  // Two frames more, so that the picture shows the last step drawn.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  if (png) await page.screenshot({ path: png });
  console.log(JSON.stringify({ ...(await status(page)), title: await page.title(), waited }));
} finally {
  await browser.close();
}
