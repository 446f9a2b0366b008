// SCARA Lab: a lighter 3-D canvas where WebGL is drawn in software (no GPU: SwiftShader,
// llvmpipe...). There, every frame of the scene costs tens of milliseconds of CPU, and
// viser's page applies the server's messages (a slider's new panels) only between two
// frames: the cost of a frame is the delay of every move. So, on software rendering only,
// the scene's WebGL context is asked for without multisampling (antialias: false; edges
// are a little jagged). A real GPU keeps viser's defaults. Documented in the README
// ("Performance"); the page's address can force either way: ?quality=full or
// ?quality=light (address.js keeps that parameter in the address as the tab moves).
(() => {
  const SOFTWARE = /swiftshader|llvmpipe|softpipe|software|microsoft basic render/i;

  // The renderer's name, from a throwaway WebGL context (released at once).
  function rendererName() {
    try {
      const canvas = document.createElement("canvas");
      canvas.width = canvas.height = 1;
      const gl = canvas.getContext("webgl");
      if (!gl) return "";
      const info = gl.getExtension("WEBGL_debug_renderer_info");
      const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
      const lose = gl.getExtension("WEBGL_lose_context");
      if (lose) lose.loseContext();
      return name;
    } catch (e) {
      return "";
    }
  }

  // "light" or "full": the address's choice, else light on a software renderer.
  function decide(query, renderer) {
    const asked = new URLSearchParams(query).get("quality");
    if (asked === "light" || asked === "full") return asked;
    return SOFTWARE.test(renderer) ? "light" : "full";
  }

  const renderer = rendererName();
  const quality = decide(window.location.search, renderer);
  window.scaraLabRenderQuality = { quality, renderer, decide };
  if (quality !== "light") return;

  const getContext = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (type, attributes) {
    if (type === "webgl2" || type === "webgl") {
      return getContext.call(this, type, { ...(attributes || {}), antialias: false });
    }
    return getContext.call(this, type, attributes);
  };
})();
