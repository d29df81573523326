"""Headless Chromium for the viewer's tests and evaluation (Debian's chromium and chromium-driver,
driven by Debian's python3-selenium: run with /usr/bin/python3)."""
import time

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service


def browser(width=1400, height=900):
    o = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              f"--window-size={width},{height}"):
        o.add_argument(a)
    o.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def wait_js(d, js, timeout=30.0):
    """The value of js once it is truthy, or None after timeout seconds."""
    end = time.time() + timeout
    while time.time() < end:
        v = d.execute_script("try { return " + js + "; } catch (e) { return null; }")
        if v:
            return v
        time.sleep(0.1)
    return None


# Frames per second and the longest frame over `seconds` of requestAnimationFrame.
FPS_JS = """
  const done = arguments[arguments.length - 1], seconds = arguments[0]; let n = 0, worst = 0, last = performance.now();
  const t0 = last;
  function f(now) { n++; worst = Math.max(worst, now - last); last = now;
    if (now - t0 < seconds * 1000) requestAnimationFrame(f); else done([n / seconds, worst]); }
  requestAnimationFrame(f);"""
