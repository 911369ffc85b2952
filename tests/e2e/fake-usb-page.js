// Injected into the page before its scripts (an init script): a fake
// navigator.usb whose one device stands for a candleLight (1d50:606f). The
// page only asks for it on a click; the worker opens it, through
// fake-usb-worker.js. The filters asked for are kept for the test.
(() => {
  // The one chosen: CANDLE-0001, unless a test sets window.__usbChosen.
  const device = () => ({ vendorId: 0x1d50, productId: 0x606f, productName: 'candleLight USB to CAN adapter', serialNumber: window.__usbChosen ?? 'CANDLE-0001' });
  const usb = {
    requestDevice: async (options) => {
      window.__usbFilters = options?.filters;
      return device();
    },
    getDevices: async () => [device()],
    addEventListener() {},
    removeEventListener() {},
  };
  Object.defineProperty(navigator, 'usb', { value: usb, configurable: true });
})();
