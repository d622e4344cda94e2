// What web/bench.mjs and web/files_test.mjs share: Debian's Chromium,
// headless, launched by playwright-core (from npm, found on NODE_PATH)
// with the flags the closed network needs, and the page's status.
import { createRequire } from "node:module";

// require (not import) so that NODE_PATH finds playwright-core.
const { chromium } = createRequire(import.meta.url)("playwright-core");

export const FLAGS = [
  "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
];

/** A fresh headless browser. */
export const launch = () => chromium.launch({ executablePath: "/usr/bin/chromium", args: FLAGS });

/** The page's #marsim-status data (step, state, digest, timings, error);
 * empty where the page has no such element. */
export const status = (page) =>
  page.evaluate(() => ({ ...document.getElementById("marsim-status")?.dataset }));

/** Waits until the page has stopped (or failed, with `failed`), at most
 * `timeout` ms; past it, Playwright's TimeoutError. */
export const stopped = (page, failed = false, timeout = 600000) =>
  page.waitForFunction((failed) => {
    const s = document.getElementById("marsim-status")?.dataset;
    return s?.state === "stopped" || (failed && s?.error);
  }, failed, { timeout, polling: 200 });
