// Feed for a 5x5 window over a raster stream: 4 line buffers and the stream position, one slot per
// enabled cycle. `column` is the newest window column, one cycle after the input: element r is the
// pixel at dy = r - 2 (r = 4 is the input row). The consumer shifts it into its own 5x5 registers
// (so no window-wide bus exists: Verilator simulates narrow signals much faster); the win_* flags
// belong to the window those registers then hold. The window is centred 2 rows and 2 columns
// behind the newest input, so the output stream lags the input by 2*width + 2 slots (flush slots
// after the frame supply the rest).
module harris_window5 #(
    parameter integer DATA_BITS = 15,
    parameter integer MAX_WIDTH = 640,
    parameter integer ADDR_BITS = 10
) (
    input  wire                    clk,
    input  wire                    rst,
    input  wire                    ce,
    input  wire                    clear,
    input  wire [10:0]             width,
    input  wire [10:0]             height,
    input  wire [DATA_BITS-1:0]    in_data,
    input  wire                    in_first,
    output wire [5*DATA_BITS-1:0]  column,
    output reg                     win_valid = 1'b0,
    output reg                     win_first = 1'b0,
    output reg                     win_last = 1'b0,
    output reg                     win_interior = 1'b0
);
    wire        pos_valid, pos_first, pos_last;
    wire [10:0] pos_x, pos_y, in_col;
    wire [21:0] in_index;
    wire        active;
    wire [21:0] lag = {10'd0, width, 1'b0} + 22'd2;

    harris_stream_position position (
        .clk(clk), .rst(rst), .ce(ce), .clear(clear), .in_first(in_first),
        .width(width), .height(height), .lag(lag),
        .active(active), .in_index(in_index), .in_col(in_col),
        .out_valid(pos_valid), .out_first(pos_first), .out_last(pos_last),
        .out_x(pos_x), .out_y(pos_y));

    wire [5*DATA_BITS-1:0] taps;
    harris_line_buffers #(.DATA_BITS(DATA_BITS), .COUNT(4), .MAX_WIDTH(MAX_WIDTH),
                          .ADDR_BITS(ADDR_BITS)) lines (
        .clk(clk), .ce(ce), .addr(in_col[ADDR_BITS-1:0]), .in_data(in_data), .taps(taps));

    // Interior: the whole 5x5 window lies inside the frame (harris_ref.h border rule).
    wire [11:0] x_ext = {1'b0, pos_x};
    wire [11:0] y_ext = {1'b0, pos_y};
    wire interior_now = (pos_x >= 11'd2) && (pos_y >= 11'd2) &&
                        (x_ext + 12'd2 < {1'b0, width}) && (y_ext + 12'd2 < {1'b0, height});

    // Position flags wait one cycle for the line-buffer read, then ride with the window.
    reg tap_valid = 1'b0, tap_first = 1'b0, tap_last = 1'b0, tap_interior = 1'b0;
    always @(posedge clk) begin
        if (rst || clear) begin
            tap_valid <= 1'b0; tap_first <= 1'b0; tap_last <= 1'b0; tap_interior <= 1'b0;
            win_valid <= 1'b0; win_first <= 1'b0; win_last <= 1'b0; win_interior <= 1'b0;
        end else if (ce) begin
            tap_valid <= pos_valid;
            tap_first <= pos_first;
            tap_last <= pos_last;
            tap_interior <= pos_valid && interior_now;
            win_valid <= tap_valid;
            win_first <= tap_first;
            win_last <= tap_last;
            win_interior <= tap_interior;
        end
    end

    genvar r;
    generate
        for (r = 0; r < 5; r = r + 1) begin : rows
            assign column[r*DATA_BITS +: DATA_BITS] = taps[(4 - r)*DATA_BITS +: DATA_BITS];
        end
    endgenerate

    wire unused = &{1'b0, active, in_index, in_col[10]};  // the address needs ADDR_BITS
endmodule
