// COUNT cascaded line buffers over one raster stream: taps[0] is the current input and taps[k] the
// pixel k rows above it in the same column, all valid one enabled cycle after `in_data` is given.
// Each buffer is a simple dual-port RAM (read at `addr` now, write the pending word one slot later)
// so it maps to block RAM; the one-slot write delay never hits the address being read for width >= 2.
module harris_line_buffers #(
    parameter integer DATA_BITS = 15,
    parameter integer COUNT = 4,
    parameter integer MAX_WIDTH = 640,
    parameter integer ADDR_BITS = 10
) (
    input  wire                          clk,
    input  wire                          ce,
    input  wire [ADDR_BITS-1:0]          addr,
    input  wire [DATA_BITS-1:0]          in_data,
    output wire [(COUNT+1)*DATA_BITS-1:0] taps
);
    reg [DATA_BITS-1:0] newest = {DATA_BITS{1'b0}};
    reg [ADDR_BITS-1:0] write_addr = {ADDR_BITS{1'b0}};
    wire [DATA_BITS-1:0] read_word [0:COUNT];

    always @(posedge clk) begin
        if (ce) begin
            newest <= in_data;
            write_addr <= addr;
        end
    end
    assign read_word[0] = newest;

    genvar k;
    generate
        for (k = 0; k < COUNT; k = k + 1) begin : buffer
            reg [DATA_BITS-1:0] ram [0:MAX_WIDTH-1];
            reg [DATA_BITS-1:0] q = {DATA_BITS{1'b0}};
            integer i;
            initial begin
                for (i = 0; i < MAX_WIDTH; i = i + 1) ram[i] = {DATA_BITS{1'b0}};
            end
            always @(posedge clk) begin
                if (ce) begin
                    q <= ram[addr];
                    // Row k's buffer takes what row k-1's buffer held in this column.
                    ram[write_addr] <= read_word[k];
                end
            end
            assign read_word[k+1] = q;
        end
        for (k = 0; k <= COUNT; k = k + 1) begin : tap
            assign taps[k*DATA_BITS +: DATA_BITS] = read_word[k];
        end
    endgenerate
endmodule
